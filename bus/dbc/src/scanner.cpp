#include "scanner.hpp"

#include <charconv>
#include <cmath>

#include <fmt/format.h>

#include "vecusim/error.hpp"

namespace vecusim::dbc::detail {
namespace {

constexpr bool is_name_char(char c) noexcept {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
}
constexpr bool is_digit(char c) noexcept { return c >= '0' && c <= '9'; }

}  // namespace

Scanner::Scanner(std::string_view text, const std::string& source_name) noexcept
    : begin_(text.data()),
      pos_(text.data()),
      end_(text.data() + text.size()),
      line_start_(text.data()),
      last_token_end_(text.data()),
      source_(source_name) {
  if (text.substr(0, 3) == "\xEF\xBB\xBF") pos_ += 3;  // UTF-8 byte order mark
  line_start_ = pos_;
}

bool Scanner::skip_blanks() noexcept {
  while (pos_ < end_) {
    const char c = *pos_;
    if (c == '\n') {
      ++line_;
      line_start_ = ++pos_;
    } else if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
      ++pos_;
    } else if (at_line_comment()) {
      skip_line_comment();
    } else {
      return true;
    }
  }
  return false;
}

// "//" cannot start a DBC token, so outside a string it can only be a C++-style comment,
// which cantools and some generators accept: it runs to the end of the line.
bool Scanner::at_line_comment() const noexcept { return pos_ + 1 < end_ && pos_[0] == '/' && pos_[1] == '/'; }

void Scanner::skip_line_comment() noexcept {
  while (pos_ < end_ && *pos_ != '\n') ++pos_;
}

bool Scanner::next_at_column_one() noexcept { return skip_blanks() && pos_ == line_start_; }

bool Scanner::next_on_same_line() noexcept { return skip_blanks() && line_ == last_token_line_; }

std::uint32_t Scanner::column_of(const char* p) noexcept {
  // Columns count characters, not UTF-8 bytes. Tokens are read forwards, so counting on
  // from the last column asked for on this line keeps the work linear in the line length.
  const bool mark_usable = column_mark_line_ == line_ && column_mark_ >= line_start_ && column_mark_ <= p;
  const char* from = mark_usable ? column_mark_ : line_start_;
  std::uint32_t col = mark_usable ? column_at_mark_ : 1;
  for (const char* q = from; q < p; ++q)
    if ((static_cast<unsigned char>(*q) & 0xC0) != 0x80) ++col;
  column_mark_ = p;
  column_mark_line_ = line_;
  column_at_mark_ = col;
  return col;
}

SourceLocation Scanner::location() noexcept {
  skip_blanks();
  return {line_, column_of(pos_)};
}

bool Scanner::try_name(std::string_view& out) noexcept {
  if (!skip_blanks() || !is_name_char(*pos_)) return false;
  const char* start = pos_;
  while (pos_ < end_ && is_name_char(*pos_)) ++pos_;
  out = std::string_view(start, static_cast<std::size_t>(pos_ - start));
  last_token_end_ = pos_;
  last_token_line_ = line_;
  return true;
}

std::string_view Scanner::peek_name() noexcept {
  if (!skip_blanks() || !is_name_char(*pos_)) return {};
  const char* p = pos_;
  while (p < end_ && is_name_char(*p)) ++p;
  return std::string_view(pos_, static_cast<std::size_t>(p - pos_));
}

char Scanner::peek_after_name() noexcept {
  const std::string_view next = peek_name();
  if (next.empty()) return '\0';
  const char* p = next.data() + next.size();
  while (p < end_ && (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\f' || *p == '\v')) ++p;
  if (p == end_ || (p + 1 < end_ && p[0] == '/' && p[1] == '/')) return '\n';
  return *p;
}

std::string_view Scanner::name(std::string_view what) {
  std::string_view out;
  if (!try_name(out)) fail_expected(what);
  return out;
}

std::string Scanner::quoted(std::string_view what) {
  if (peek() != '"') fail_expected(what);
  const SourceLocation start = location();
  ++pos_;
  std::string out;
  const char* run = pos_;
  while (pos_ < end_) {
    const char c = *pos_;
    if (c == '"') {
      out.append(run, pos_);
      ++pos_;
      last_token_end_ = pos_;
      last_token_line_ = line_;
      return out;
    }
    if (c == '\\' && pos_ + 1 < end_ && (pos_[1] == '"' || pos_[1] == '\\')) {
      out.append(run, pos_);
      out += pos_[1];
      pos_ += 2;
      run = pos_;
      continue;
    }
    if (c == '\r' && pos_ + 1 < end_ && pos_[1] == '\n') {
      // A line end inside a string is "\n" whatever the file uses (as cantools reads it).
      out.append(run, pos_);
      run = ++pos_;
      continue;
    }
    if (c == '\n') {
      ++line_;
      line_start_ = pos_ + 1;
    }
    ++pos_;
  }
  fail_at(start, "string is not closed (missing '\"')");
}

bool Scanner::next_is_number() noexcept {
  if (!skip_blanks()) return false;
  const char c = *pos_;
  if (is_digit(c)) return true;
  if ((c == '-' || c == '+' || c == '.') && pos_ + 1 < end_) {
    const char d = pos_[1];
    return is_digit(d) || (d == '.' && c != '.' && pos_ + 2 < end_ && is_digit(pos_[2]));
  }
  return false;
}

NumberToken Scanner::number(std::string_view what) {
  if (!next_is_number()) fail_expected(what);
  NumberToken t;
  t.where = location();
  const char* start = pos_;
  const char* p = pos_;
  if (*p == '-' || *p == '+') ++p;
  bool integral = true;
  while (p < end_ && is_digit(*p)) ++p;
  if (p < end_ && *p == '.') {
    integral = false;
    ++p;
    while (p < end_ && is_digit(*p)) ++p;
  }
  if (p < end_ && (*p == 'e' || *p == 'E')) {
    const char* q = p + 1;
    if (q < end_ && (*q == '-' || *q == '+')) ++q;
    if (q < end_ && is_digit(*q)) {
      integral = false;
      p = q;
      while (p < end_ && is_digit(*p)) ++p;
    }
  }
  pos_ = p;
  last_token_end_ = pos_;
  last_token_line_ = line_;
  t.text = std::string_view(start, static_cast<std::size_t>(p - start));
  t.integral = integral;
  return t;
}

double Scanner::to_double(const NumberToken& t) {
  std::string_view s = t.text;
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec == std::errc::result_out_of_range) {
    // Beyond double: keep the sign, make it infinite, as strtod does.
    return s.front() == '-' ? -HUGE_VAL : HUGE_VAL;
  }
  (void)ptr;
  return v;
}

double Scanner::real(std::string_view what) { return to_double(number(what)); }

std::int64_t Scanner::integer(std::string_view what) {
  const NumberToken t = number(what);
  std::string_view s = t.text;
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (t.integral) {
    std::int64_t v = 0;
    const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec == std::errc() && ptr == s.data() + s.size()) return v;
    fail_at(t.where, fmt::format("{} '{}' does not fit in a 64-bit integer", what, t.text));
  }
  // "1.0" and "1E3" are integers written as reals; accept them when they are whole.
  const double d = to_double(t);
  if (std::nearbyint(d) == d && std::fabs(d) < 9.2e18) return static_cast<std::int64_t>(d);
  fail_at(t.where, fmt::format("expected {} (an integer), found '{}'", what, t.text));
}

std::int64_t Scanner::integer_bits(std::string_view what) {
  if (skip_blanks() && is_digit(*pos_)) {
    // Above 2^63 - 1 only as unsigned digits; anything else is an ordinary integer.
    const char* p = pos_;
    while (p < end_ && is_digit(*p)) ++p;
    const bool plain_digits = p == end_ || (*p != '.' && *p != 'e' && *p != 'E');
    std::uint64_t v = 0;
    const auto [ptr, ec] = std::from_chars(pos_, p, v);
    (void)ptr;
    if (plain_digits && ec == std::errc() && v > static_cast<std::uint64_t>(INT64_MAX))
      return static_cast<std::int64_t>(unsigned_integer(what));
  }
  return integer(what);
}

std::uint64_t Scanner::unsigned_integer(std::string_view what) {
  if (!skip_blanks() || !is_digit(*pos_)) fail_expected(what);
  const SourceLocation where = location();
  const char* start = pos_;
  while (pos_ < end_ && is_digit(*pos_)) ++pos_;
  std::uint64_t v = 0;
  const auto [ptr, ec] = std::from_chars(start, pos_, v);
  (void)ptr;
  last_token_end_ = pos_;
  last_token_line_ = line_;
  if (ec != std::errc())
    fail_at(where, fmt::format("{} '{}' does not fit in 64 bits", what, std::string_view(start, pos_)));
  return v;
}

void Scanner::expect(char c, std::string_view what) {
  if (peek() != c) fail_expected(what);
  ++pos_;
  last_token_end_ = pos_;
  last_token_line_ = line_;
}

bool Scanner::accept(char c) noexcept {
  if (peek() != c) return false;
  ++pos_;
  last_token_end_ = pos_;
  last_token_line_ = line_;
  return true;
}

void Scanner::skip_statement() {
  const SourceLocation start = location();
  while (pos_ < end_) {
    const char c = *pos_;
    if (c == ';') {
      ++pos_;
      last_token_end_ = pos_;
      last_token_line_ = line_;
      return;
    }
    if (c == '"') {
      quoted("a string");
      continue;
    }
    if (at_line_comment()) {
      skip_line_comment();
      continue;
    }
    if (c == '\n') {
      ++line_;
      line_start_ = pos_ + 1;
    }
    ++pos_;
  }
  fail_at(start, "statement is not terminated (missing ';')");
}

void Scanner::skip_token() {
  if (!skip_blanks()) return;
  if (*pos_ == '"') {
    quoted("a string");
    return;
  }
  if (is_name_char(*pos_))
    while (pos_ < end_ && is_name_char(*pos_)) ++pos_;
  else
    ++pos_;
  last_token_end_ = pos_;
  last_token_line_ = line_;
}

std::string Scanner::describe_next() {
  if (!skip_blanks()) return "end of file";
  const char c = *pos_;
  if (is_name_char(c) || c == '-' || c == '+' || c == '.') {
    const char* p = pos_;
    while (p < end_ && (is_name_char(*p) || *p == '.' || *p == '-' || *p == '+') && p - pos_ < 40) ++p;
    return fmt::format("'{}'", std::string_view(pos_, static_cast<std::size_t>(p - pos_)));
  }
  if (c == '"') return "a string";
  if (static_cast<unsigned char>(c) < 0x20) return fmt::format("character 0x{:02X}", static_cast<unsigned char>(c));
  const char* p = pos_ + 1;
  while (p < end_ && (static_cast<unsigned char>(*p) & 0xC0) == 0x80) ++p;  // whole UTF-8 character
  return fmt::format("'{}'", std::string_view(pos_, static_cast<std::size_t>(p - pos_)));
}

std::string Scanner::format_error(SourceLocation where, std::string_view message) const {
  return fmt::format("{}:{}:{}: error: {}", source_, where.line, where.column, message);
}

std::string Scanner::format_warning(SourceLocation where, std::string_view message) const {
  return fmt::format("{}:{}:{}: warning: {}", source_, where.line, where.column, message);
}

void Scanner::fail(std::string_view message) { fail_at(location(), message); }

void Scanner::fail_at(SourceLocation where, std::string_view message) const {
  throw SyntaxError(format_error(where, message), where, std::string(message));
}

void Scanner::fail_expected(std::string_view what) {
  const SourceLocation where = location();
  fail_at(where, fmt::format("expected {}, found {}", what, describe_next()));
}

}  // namespace vecusim::dbc::detail
