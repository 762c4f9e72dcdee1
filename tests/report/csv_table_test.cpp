#include "vecusim/report/csv_table.hpp"

#include <filesystem>
#include <random>
#include <string>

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

// Files without quotes, spaces, tabs and carriage returns are split without libcsv; the
// same file with its first field quoted goes through libcsv and must give the same table, or
// the same error with the same line, for random contents: empty fields, blank lines, rows of
// the wrong length, with and without a line feed at the end.
TEST(CsvTable, PlainFilesReadAsLibcsvReadsThem) {
  const auto dir = test::fresh_dir("csv-plain");
  std::mt19937 rng(3);
  auto pick = [&](int n) { return static_cast<int>(rng() % static_cast<unsigned>(n)); };
  auto field = [&] {
    std::string f;
    for (int i = pick(4); i > 0; --i) f += "a1.-e"[pick(5)];
    return f;
  };
  auto read = [](const std::filesystem::path& file, CsvTable& t) {
    try {
      t = read_csv(file);
      return std::string();
    } catch (const Error& e) {
      return std::string(e.what());
    }
  };
  int errors = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int columns = 1 + pick(4);
    std::string rest;  // of the header, after its first field
    for (int c = 1; c < columns; ++c) rest += ",h" + std::to_string(c);
    std::string body;
    for (int r = pick(6); r > 0; --r) {
      if (pick(5) == 0) body += "\n";  // a blank line
      const int n = pick(8) == 0 ? 1 + pick(5) : columns;
      for (int c = 0; c < n; ++c) {
        if (c > 0) body += ',';
        body += field();
      }
      body += "\n";
    }
    if (pick(2) == 0 && !body.empty()) body.pop_back();
    rest += '\n';
    rest += body;
    std::string plain_text = "h0";
    std::string quoted_text = "\"h0\"";
    test::write(dir / "p.csv", plain_text.append(rest));
    test::write(dir / "q.csv", quoted_text.append(rest));
    CsvTable plain, quoted;
    const std::string plain_error = read(dir / "p.csv", plain);
    const std::string quoted_error = read(dir / "q.csv", quoted);
    ASSERT_EQ(plain_error.empty(), quoted_error.empty()) << body;
    if (!plain_error.empty()) {
      ++errors;
      EXPECT_EQ(plain_error.substr(plain_error.find(':')), quoted_error.substr(quoted_error.find(':'))) << body;
      continue;
    }
    EXPECT_EQ(plain.header, quoted.header);
    ASSERT_EQ(plain.row_count(), quoted.row_count()) << body;
    for (std::size_t r = 0; r < plain.row_count(); ++r)
      for (std::size_t k = 0; k < plain.header.size(); ++k) EXPECT_EQ(plain.field(r, k), quoted.field(r, k)) << body;
  }
  EXPECT_GT(errors, 20);  // rows of the wrong length were among them

  // What only libcsv knows: spaces around unquoted fields are not part of them, CR LF ends
  // a line, quotes enclose.
  // Each of them alone in a file.
  auto second_field = [&](const char* name, const std::string& text) {
    test::write(dir / name, text);
    const CsvTable t = read_csv(dir / name);
    EXPECT_EQ(t.row_count(), 1u) << name;
    return t.row_count() == 1 && t.header.size() == 2 ? std::string(t.field(0, 1)) : std::string("?");
  };
  EXPECT_EQ(second_field("spaces.csv", "a,b\n1, 2 \n"), "2");
  EXPECT_EQ(second_field("tabs.csv", "a,b\n1,\t2\t\n"), "2");
  EXPECT_EQ(second_field("crlf.csv", "a,b\r\n1,2\r\n"), "2");
  EXPECT_EQ(second_field("quotes.csv", "a,b\n1,\"2,3\"\n"), "2,3");
  // A blank line after the first row: libcsv reads the whole file again.
  test::write(dir / "blank.csv", "h0,h1\na,b\n\nc,d\n");
  const CsvTable blank = read_csv(dir / "blank.csv");
  ASSERT_EQ(blank.row_count(), 2u);
  EXPECT_EQ(blank.field(0, 0), "a");
  EXPECT_EQ(blank.field(1, 1), "d");
}

}  // namespace
}  // namespace vecusim::report
