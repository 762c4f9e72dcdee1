#include "vecusim/report/csv_table.hpp"

#include <charconv>
#include <fstream>

#include <csv.h>
#include <fmt/format.h>

#include "vecusim/error.hpp"

namespace vecusim::report {
namespace {

struct Collector {
  CsvTable* table = nullptr;
  bool in_header = true;
  std::size_t fields = 0;  // of the current row
  std::size_t line = 0;
  std::string error;

  static void on_field(void* data, std::size_t size, void* self) {
    auto& c = *static_cast<Collector*>(self);
    const auto* text = static_cast<const char*>(data);
    if (c.in_header) {
      c.table->header.emplace_back(text, size);
    } else {
      c.table->text.append(text, size);
      c.table->field_ends.push_back(c.table->text.size());
    }
    ++c.fields;
  }
  static void on_row(int, void* self) {
    auto& c = *static_cast<Collector*>(self);
    ++c.line;
    CsvTable& t = *c.table;
    if (c.in_header) {
      c.in_header = false;
    } else if (c.fields != t.header.size()) {
      if (c.error.empty())
        c.error = fmt::format("{}:{}: error: {} fields, but the header has {}", t.file.string(), c.line, c.fields,
                              t.header.size());
      // The row is dropped: its fields come off the end again.
      t.field_ends.resize(t.field_ends.size() - c.fields);
      t.text.resize(t.field_ends.empty() ? 0 : t.field_ends.back());
    }
    c.fields = 0;
  }
};

}  // namespace

std::optional<std::size_t> CsvTable::column(std::string_view name) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return i;
  return std::nullopt;
}

std::vector<double> CsvTable::numbers(std::size_t col) const {
  std::vector<double> out;
  out.reserve(row_count());
  for (std::size_t r = 0; r < row_count(); ++r) {
    const std::string_view f = field(r, col);
    double v = 0;
    const auto [end, ec] = std::from_chars(f.data(), f.data() + f.size(), v);
    if (ec != std::errc() || end != f.data() + f.size())
      throw Error(errc::bad_input_file, fmt::format("{}:{}: error: column '{}' holds '{}', which is not a number",
                                                    file.string(), r + 2, header[col], f));
    out.push_back(v);
  }
  return out;
}

std::vector<TimePoint> CsvTable::times(std::size_t col) const {
  std::vector<TimePoint> out;
  out.reserve(row_count());
  for (std::size_t r = 0; r < row_count(); ++r) {
    try {
      out.push_back(time_zero + parse_duration(std::string(field(r, col)) + "s"));
    } catch (const Error& e) {
      throw Error(errc::bad_input_file,
                  fmt::format("{}:{}: error: column '{}': {}", file.string(), r + 2, header[col], e.what()));
    }
  }
  return out;
}

CsvTable read_csv(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error(errc::bad_input_file, fmt::format("error: cannot read '{}'", file.string()));
  CsvTable table;
  table.file = file;
  Collector collector;
  collector.table = &table;
  csv_parser parser;
  if (csv_init(&parser, CSV_STRICT | CSV_STRICT_FINI) != 0) throw std::bad_alloc();
  std::vector<char> buffer(1 << 16);
  bool ok = true;
  while (ok && in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    const auto n = static_cast<std::size_t>(in.gcount());
    if (n == 0) break;
    ok = csv_parse(&parser, buffer.data(), n, &Collector::on_field, &Collector::on_row, &collector) == n;
  }
  if (ok) ok = csv_fini(&parser, &Collector::on_field, &Collector::on_row, &collector) == 0;
  const std::string parse_error = ok ? "" : csv_strerror(csv_error(&parser));
  csv_free(&parser);
  if (!ok)
    throw Error(errc::bad_input_file,
                fmt::format("{}:{}: error: not valid CSV: {}", file.string(), collector.line + 1, parse_error));
  if (!collector.error.empty()) throw Error(errc::bad_input_file, collector.error);
  if (table.header.empty()) throw Error(errc::bad_input_file, fmt::format("{}: error: empty file", file.string()));
  return table;
}

}  // namespace vecusim::report
