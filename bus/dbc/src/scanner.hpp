// The token level of the DBC parser: names, numbers, quoted strings and punctuation, read
// on demand by the statement parser (DBC's grammar needs context to tell a node name from a
// number, so there is no separate token stream). Keeps the line and column of every token
// for "file:line:col: error: expected ..., found ..." messages.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "vecusim/dbc/attributes.hpp"
#include "vecusim/error.hpp"

namespace vecusim::dbc::detail {

/// What the scanner throws for text that does not follow the grammar: an Error whose text
/// is "file:line:col: error: message", with the place and the message kept apart so that a
/// statement read for information only can turn it into a warning (see Parser).
class SyntaxError : public Error {
 public:
  SyntaxError(const std::string& text, SourceLocation where, std::string message)
      : Error(errc::bad_input_file, text), where_(where), message_(std::move(message)) {}

  SourceLocation where() const noexcept { return where_; }
  const std::string& message() const noexcept { return message_; }

 private:
  SourceLocation where_;
  std::string message_;
};

/// A number as written: its text, and whether it is an integer (no '.', no exponent).
struct NumberToken {
  std::string_view text;
  bool integral = false;
  SourceLocation where;
};

class Scanner {
 public:
  Scanner(std::string_view text, const std::string& source_name) noexcept;

  /// Skips spaces, tabs, line ends and "//" comments; returns false at the end of the text.
  bool skip_blanks() noexcept;
  bool at_end() noexcept { return !skip_blanks(); }
  /// The next character after blanks, or '\0' at the end.
  char peek() noexcept { return skip_blanks() ? *pos_ : '\0'; }
  /// The next token starts in column 1 (statements do; continuation lines are indented).
  bool next_at_column_one() noexcept;
  /// The next token is on the line where the previous token ended.
  bool next_on_same_line() noexcept;

  /// Location of the next token (after blanks).
  SourceLocation location() noexcept;
  std::uint32_t line() const noexcept { return line_; }

  /// A name: letters, digits and '_' (DBC names are C identifiers, but real files start
  /// some with a digit, so a leading digit is accepted).
  std::string_view name(std::string_view what);
  /// A name if the next token is one.
  bool try_name(std::string_view& out) noexcept;
  /// The next token if it is a name, without taking it; empty otherwise.
  std::string_view peek_name() noexcept;
  /// What follows the next token, a name, on its line: the first character after blanks,
  /// or '\n' when the line (or the text) ends there or a "//" comment follows. '\0' when
  /// the next token is not a name.
  char peek_after_name() noexcept;
  /// A double-quoted string; \" inside it is a quote, and a CRLF line end is "\n".
  std::string quoted(std::string_view what);
  bool next_is_quote() noexcept { return peek() == '"'; }

  NumberToken number(std::string_view what);
  double real(std::string_view what);
  std::int64_t integer(std::string_view what);
  /// An integer from -2^63 to 2^64 - 1, as its 64 bits (two's complement): the raw values of
  /// 64-bit signals, which may be unsigned and above 2^63 - 1.
  std::int64_t integer_bits(std::string_view what);
  /// Digits only (no sign): ids, bit positions, multiplexer values.
  std::uint64_t unsigned_integer(std::string_view what);
  bool next_is_number() noexcept;

  void expect(char c, std::string_view what);
  bool accept(char c) noexcept;

  /// Skips to the ';' that ends the current statement (strings may contain ';').
  void skip_statement();
  /// Skips the next token: a name or number, a string, or one other character.
  void skip_token();

  [[noreturn]] void fail(std::string_view message);
  [[noreturn]] void fail_at(SourceLocation where, std::string_view message) const;
  /// "expected <what>, found <the next token>".
  [[noreturn]] void fail_expected(std::string_view what);

  /// "file:line:col: error: message", the form every parser error has.
  std::string format_error(SourceLocation where, std::string_view message) const;
  std::string format_warning(SourceLocation where, std::string_view message) const;

  static double to_double(const NumberToken& t);

 private:
  bool at_line_comment() const noexcept;
  void skip_line_comment() noexcept;
  std::string describe_next();
  std::uint32_t column_of(const char* p) noexcept;

  const char* begin_;
  const char* pos_;
  const char* end_;
  const char* line_start_;
  const char* last_token_end_;
  std::uint32_t line_ = 1;
  std::uint32_t last_token_line_ = 1;
  // The last column computed, so that the next one on the same line counts on from it: a
  // VAL_ or VAL_TABLE_ with thousands of entries is one long line, and counting every
  // token's column from the line start made reading it quadratic.
  const char* column_mark_ = nullptr;
  std::uint32_t column_mark_line_ = 0;
  std::uint32_t column_at_mark_ = 1;
  const std::string& source_;
};

}  // namespace vecusim::dbc::detail
