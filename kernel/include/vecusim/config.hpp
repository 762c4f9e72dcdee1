// Checked access to one TOML table of a scenario: every key a module reads is marked, and
// finish() refuses the keys nobody read, naming the closest valid one. Every error has the
// form
//     configs/sil.toml:12:5: error: [[plant]] 'vehicle': unknown key 'mas_kg'; did you mean 'mass_kg'?
// with the location of the offending key or value (toml++ keeps it for every node, also
// across includes and --set overrides). ErrorList gathers such errors, to report every
// error of a scenario at once.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "vecusim/error.hpp"
#include "vecusim/time.hpp"

namespace vecusim {

/// "file:line:col" of a TOML node; "file" alone when the line is unknown or the node came
/// from a command-line override ("--set simulation.seed=2").
std::string to_string(const toml::source_region& where);

/// Throws vecusim::Error (errc::bad_scenario) with "<where>: error: <message>".
[[noreturn]] void config_error(const toml::source_region& where, std::string_view message);

/// The closest of `candidates` to `word` by edit distance, if it is close enough to be a
/// likely typo (at most one edit per four characters, at least one).
std::optional<std::string> closest_match(std::string_view word, const std::vector<std::string>& candidates);

/// For the `kind` key of a section whose kinds the modules register ([[fault]], [[check]]):
/// "is 'x', which is not a <what> kind; did you mean 'y'? The kinds are:" and a line per
/// kind with its description.
std::string unknown_kind_of(std::string_view what, std::string_view kind,
                            const std::vector<std::pair<std::string, std::string>>& kinds);

/// Errors gathered to be reported together, as one Error whose message has one error a line,
/// in file order (by file, line and column; errors without a line, such as those of --set
/// overrides, after them in the order they came), at most `shown` of them, then
/// "... and N more errors". The first error gathered decides the code.
class ErrorList {
 public:
  static constexpr std::size_t shown = 20;

  /// An error (errc::bad_scenario) at `where`, as config_error says it.
  void add(const toml::source_region& where, std::string_view message);
  /// Every line of the message is an error of its own (ConfigTable::finish and an
  /// ErrorList throw several at once). An error said already is not said again: a step
  /// that reads what a failed step read fails the same way.
  void add(const Error& error);

  /// Runs `step`; an Error it throws is added, and false returned. An error that is not
  /// an input error (a component's code failed) ends the build at once: it is rethrown,
  /// with the errors gathered before it, if any.
  template <class Step>
  bool attempt(Step&& step) {
    try {
      step();
      return true;
    } catch (const Error& e) {
      caught(e);
      return false;
    }
  }

  bool empty() const noexcept { return errors_.empty(); }
  std::size_t size() const noexcept { return errors_.size() + unshown_; }
  /// Throws the errors gathered, if any.
  void throw_if_any() const;

 private:
  struct Entry {
    bool unplaced;  // without a file, line and column
    std::string file;
    std::uint32_t line;
    std::uint32_t column;
    std::string text;
  };
  void add_line(std::string text);
  void caught(const Error& error);

  std::vector<Entry> errors_;
  std::size_t unshown_ = 0;  // errors counted but not said by an ErrorList thrown earlier
  std::optional<errc> code_;
};

class ConfigTable {
 public:
  /// `what` names the table in messages: "[simulation]", "[[plant]] 'vehicle'".
  ConfigTable(const toml::table& table, std::string what, std::string path = {});

  const std::string& what() const noexcept { return what_; }
  /// The dotted key path of this table from the document root ("bus.node"), empty for the root.
  const std::string& path() const noexcept { return path_; }
  const toml::table& raw() const noexcept { return *table_; }
  bool has(std::string_view key) const { return table_->contains(key); }

  /// Required value; T is double (an integer is accepted), std::int64_t, int, bool,
  /// std::string, Duration (a string such as "10ms"), or std::vector of double,
  /// std::int64_t or std::string.
  template <class T>
  T get(std::string_view key) const;
  template <class T>
  std::optional<T> get_optional(std::string_view key) const;
  template <class T>
  T get_or(std::string_view key, T fallback) const {
    auto v = get_optional<T>(key);
    return v ? std::move(*v) : std::move(fallback);
  }

  /// A file path; a relative one is taken relative to the folder of the file the value is
  /// written in (an included file's paths stay relative to that file).
  std::filesystem::path get_path(std::string_view key) const;
  std::optional<std::filesystem::path> get_optional_path(std::string_view key) const;

  /// A string that must be one of `allowed`; returns its index there.
  std::size_t choice(std::string_view key, std::initializer_list<std::string_view> allowed,
                     std::optional<std::size_t> fallback = std::nullopt) const;

  /// Range checks on a value already read, with the value's location in the message.
  void require(bool condition, std::string_view key, std::string_view message) const;

  ConfigTable table(std::string_view key) const;
  std::optional<ConfigTable> optional_table(std::string_view key) const;
  /// An array of tables (TOML [[key]] or key = [{...}, ...]); empty when the key is absent.
  std::vector<ConfigTable> tables(std::string_view key) const;

  /// Marks a key as read without reading it (a module that parses it by other means).
  void mark_used(std::string_view key) const;

  const toml::source_region& source() const noexcept { return table_->source(); }
  const toml::source_region& source(std::string_view key) const;

  [[noreturn]] void fail(std::string_view key, std::string_view message) const;
  [[noreturn]] void fail(std::string_view message) const;

  /// Refuses every key that was not read. Call it after reading everything.
  void finish() const;
  /// The same, adding an error per unread key to `errors` instead of throwing.
  void finish(ErrorList& errors) const;

 private:
  const toml::node& node(std::string_view key) const;
  std::string child_name(std::string_view key) const;  // "[simulation]" -> "[simulation.outputs]"

  const toml::table* table_;
  std::string what_;
  std::string path_;
  mutable std::set<std::string, std::less<>> known_;  // every key asked for, present or not
};

/// The keys `from` (default: the start) and `until` (default: the end of the run) of
/// `entry`, as a fault's or a check's window: from not negative, until after from.
TimeWindow read_window(const ConfigTable& entry);

}  // namespace vecusim
