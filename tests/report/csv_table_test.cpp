#include "vecusim/report/csv_table.hpp"

#include <gtest/gtest.h>

#include "test_dirs.hpp"
#include "vecusim/error.hpp"

namespace vecusim::report {
namespace {

TEST(CsvTable, ReadsHeaderRowsNumbersAndExactTimes) {
  const auto dir = test::fresh_dir("csv");
  test::write(dir / "s.csv", "time_s,a,\"b,c\"\r\n0,1.5,x\r\n0.001,-2e3,\"y\"\"z\"\r\n");
  const CsvTable t = read_csv(dir / "s.csv");
  ASSERT_EQ(t.header, (std::vector<std::string>{"time_s", "a", "b,c"}));
  ASSERT_EQ(t.row_count(), 2u);
  EXPECT_EQ(t.field(0, 0), "0");
  EXPECT_EQ(t.field(0, 2), "x");
  EXPECT_EQ(t.field(1, 1), "-2e3");
  EXPECT_EQ(t.field(1, 2), "y\"z");
  EXPECT_EQ(t.numbers(1), (std::vector<double>{1.5, -2000.0}));
  EXPECT_EQ(t.times(0), (std::vector<TimePoint>{time_zero, time_zero + std::chrono::milliseconds(1)}));
  EXPECT_EQ(t.column("b,c"), 2u);
  EXPECT_EQ(t.column("nope"), std::nullopt);
}

TEST(CsvTable, EmptyFieldsAreEmptyWhereverTheyAre) {
  const auto dir = test::fresh_dir("csv-empty");
  test::write(dir / "e.csv", "a,b\n,1\n2,\n,\n");
  const CsvTable t = read_csv(dir / "e.csv");
  ASSERT_EQ(t.row_count(), 3u);
  EXPECT_EQ(t.field(0, 0), "");
  EXPECT_EQ(t.field(0, 1), "1");
  EXPECT_EQ(t.field(1, 0), "2");
  EXPECT_EQ(t.field(1, 1), "");
  EXPECT_EQ(t.field(2, 0), "");
  EXPECT_EQ(t.field(2, 1), "");
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), errc::bad_input_file);
    return e.what();
  }
  return "no error";
}

TEST(CsvTable, ErrorsNameFileAndLine) {
  const auto dir = test::fresh_dir("csv-bad");
  test::write(dir / "short.csv", "time_s,a\n0,1\n0.001\n");
  EXPECT_EQ(error_of([&] { read_csv(dir / "short.csv"); }),
            (dir / "short.csv").string() + ":3: error: 1 fields, but the header has 2");
  test::write(dir / "nan.csv", "time_s,a\n0,1\n0.001,fast\n");
  const CsvTable t = read_csv(dir / "nan.csv");
  EXPECT_EQ(error_of([&] { t.numbers(1); }),
            (dir / "nan.csv").string() + ":3: error: column 'a' holds 'fast', which is not a number");
  EXPECT_EQ(error_of([&] { read_csv(dir / "none.csv"); }), "error: cannot read '" + (dir / "none.csv").string() + "'");
  test::write(dir / "quote.csv", "time_s,a\n0,\"open\n");
  EXPECT_NE(error_of([&] { read_csv(dir / "quote.csv"); }).find("not valid CSV"), std::string::npos);
}

}  // namespace
}  // namespace vecusim::report
