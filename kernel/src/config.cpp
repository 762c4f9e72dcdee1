#include "vecusim/config.hpp"

#include <algorithm>
#include <tuple>

#include <fmt/format.h>

#include "vecusim/error.hpp"

namespace vecusim {
namespace {

std::string_view type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a float";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::date: return "a date";
    case toml::node_type::time: return "a time";
    case toml::node_type::date_time: return "a date-time";
    default: return "nothing";
  }
}

// Optimal string alignment distance: insertions, deletions, substitutions and swaps of
// two neighbours, the typos people make in keys.
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i)
    for (std::size_t j = 1; j <= b.size(); ++j) {
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

// The value conversions of ConfigTable::get, one per supported type.
template <class T>
struct Convert;

template <>
struct Convert<double> {
  static constexpr std::string_view expected = "a number";
  static std::optional<double> from(const toml::node& n) {
    if (auto v = n.as_floating_point()) return v->get();
    if (auto v = n.as_integer()) return static_cast<double>(v->get());
    return std::nullopt;
  }
};
template <>
struct Convert<std::int64_t> {
  static constexpr std::string_view expected = "an integer";
  static std::optional<std::int64_t> from(const toml::node& n) {
    if (auto v = n.as_integer()) return v->get();
    return std::nullopt;
  }
};
template <>
struct Convert<bool> {
  static constexpr std::string_view expected = "a boolean";
  static std::optional<bool> from(const toml::node& n) {
    if (auto v = n.as_boolean()) return v->get();
    return std::nullopt;
  }
};
template <>
struct Convert<std::string> {
  static constexpr std::string_view expected = "a string";
  static std::optional<std::string> from(const toml::node& n) {
    if (auto v = n.as_string()) return v->get();
    return std::nullopt;
  }
};

}  // namespace

std::string to_string(const toml::source_region& where) {
  const std::string file = where.path ? *where.path : std::string("<input>");
  if (where.begin.line == 0 || file.starts_with("--set ")) return file;
  return fmt::format("{}:{}:{}", file, where.begin.line, where.begin.column);
}

void config_error(const toml::source_region& where, std::string_view message) {
  throw Error(errc::bad_scenario, fmt::format("{}: error: {}", to_string(where), message));
}

std::optional<std::string> closest_match(std::string_view word, const std::vector<std::string>& candidates) {
  std::optional<std::string> best;
  std::size_t best_distance = std::max<std::size_t>(1, word.size() / 4) + 1;
  for (const std::string& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
  }
  return best;
}

// ---- ErrorList ---------------------------------------------------------------------------

namespace {

constexpr std::string_view error_marker = ": error: ";

// "... and 7 more errors", as ErrorList::throw_if_any ends a long list.
std::optional<std::size_t> more_errors_count(std::string_view line) {
  constexpr std::string_view head = "... and ", tail = " more errors";
  if (!line.starts_with(head) || !line.ends_with(tail) || line.size() <= head.size() + tail.size()) return std::nullopt;
  std::size_t n = 0;
  for (const char c : line.substr(head.size(), line.size() - head.size() - tail.size())) {
    if (c < '0' || c > '9') return std::nullopt;
    n = n * 10 + static_cast<std::size_t>(c - '0');
  }
  return n;
}

bool is_error_line(std::string_view line) {
  return line.starts_with("error: ") || line.find(error_marker) != std::string_view::npos ||
         more_errors_count(line).has_value();
}

// The number after the last ':' of `text`, which is cut there.
std::optional<std::uint32_t> take_number(std::string_view& text) {
  const std::size_t colon = text.rfind(':');
  if (colon == std::string_view::npos || colon + 1 == text.size() || text.size() - colon > 10) return std::nullopt;
  std::uint32_t n = 0;
  for (const char c : text.substr(colon + 1)) {
    if (c < '0' || c > '9') return std::nullopt;
    n = n * 10 + static_cast<std::uint32_t>(c - '0');
  }
  text = text.substr(0, colon);
  return n;
}

}  // namespace

void ErrorList::add(const toml::source_region& where, std::string_view message) {
  if (!code_) code_ = errc::bad_scenario;
  add_line(fmt::format("{}: error: {}", to_string(where), message));
}

void ErrorList::add(const Error& error) {
  if (!code_) code_ = static_cast<errc>(error.code().value());
  const std::string_view text = error.what();
  std::vector<std::string_view> lines;
  for (std::size_t start = 0; start <= text.size();) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    lines.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  // A message that is not a list of errors (one whose text spans lines) stays one error.
  if (lines.size() < 2 || !std::all_of(lines.begin(), lines.end(), is_error_line)) {
    add_line(std::string(text));
    return;
  }
  for (const std::string_view line : lines) {
    if (auto more = more_errors_count(line))
      unshown_ += *more;
    else
      add_line(std::string(line));
  }
}

void ErrorList::add_line(std::string text) {
  for (const Entry& e : errors_)
    if (e.text == text) return;
  Entry entry{true, {}, 0, 0, std::move(text)};
  std::string_view place = entry.text;
  const std::size_t marker = place.find(error_marker);
  if (marker != std::string_view::npos && !place.starts_with("--set ")) {
    place = place.substr(0, marker);
    const auto column = take_number(place);
    const auto line = column ? take_number(place) : std::nullopt;
    if (line) {
      entry.unplaced = false;
      entry.file = std::string(place);
      entry.line = *line;
      entry.column = *column;
    }
  }
  errors_.push_back(std::move(entry));
}

void ErrorList::caught(const Error& error) {
  if (!is_input_error(error.code())) {
    if (errors_.empty()) throw;  // as it came, with its component and time
    add(error);
    throw_if_any();
  }
  add(error);
}

void ErrorList::throw_if_any() const {
  if (errors_.empty()) return;
  std::vector<const Entry*> sorted;
  for (const Entry& e : errors_) sorted.push_back(&e);
  std::stable_sort(sorted.begin(), sorted.end(), [](const Entry* a, const Entry* b) {
    return std::tie(a->unplaced, a->file, a->line, a->column) < std::tie(b->unplaced, b->file, b->line, b->column);
  });
  std::string text;
  for (std::size_t i = 0; i < sorted.size() && i < shown; ++i) text += (i == 0 ? "" : "\n") + sorted[i]->text;
  if (size() > shown) text += fmt::format("\n... and {} more errors", size() - std::min(shown, sorted.size()));
  throw Error(*code_, text);
}

ConfigTable::ConfigTable(const toml::table& table, std::string what, std::string path)
    : table_(&table), what_(std::move(what)), path_(std::move(path)) {}

const toml::node& ConfigTable::node(std::string_view key) const {
  known_.insert(std::string(key));
  const toml::node* n = table_->get(key);
  if (n == nullptr) {
    // A required key is most often missing because it is misspelt: the misspelling is the
    // user's mistake, at its own line, so it is what the message names.
    std::vector<std::string> strangers;
    for (const auto& [k, v] : *table_)
      if (!known_.contains(k.str())) strangers.emplace_back(k.str());
    if (auto typo = closest_match(key, strangers)) {
      const toml::key& k = table_->find(*typo)->first;
      config_error(k.source().path ? k.source() : table_->get(*typo)->source(),
                   fmt::format("{}: unknown key '{}'; did you mean '{}'?", what_, *typo, key));
    }
    fail(fmt::format("missing key '{}'", key));
  }
  return *n;
}

const toml::source_region& ConfigTable::source(std::string_view key) const {
  const toml::node* n = table_->get(key);
  return n ? n->source() : table_->source();
}

void ConfigTable::mark_used(std::string_view key) const { known_.insert(std::string(key)); }

void ConfigTable::fail(std::string_view key, std::string_view message) const {
  config_error(source(key), fmt::format("{}: '{}' {}", what_, key, message));
}

void ConfigTable::fail(std::string_view message) const {
  toml::source_region where = table_->source();
  if (what_ == "scenario") where.begin = {};  // the whole file: no line to point at
  config_error(where, fmt::format("{}: {}", what_, message));
}

std::string ConfigTable::child_name(std::string_view key) const {
  if (what_ == "scenario") return fmt::format("[{}]", key);
  if (what_.size() > 2 && what_.front() == '[' && what_[1] != '[' && what_.back() == ']')
    return fmt::format("{}.{}]", what_.substr(0, what_.size() - 1), key);
  return fmt::format("{}.{}", what_, key);
}

void ConfigTable::require(bool condition, std::string_view key, std::string_view message) const {
  if (!condition) fail(key, message);
}

template <class T>
T ConfigTable::get(std::string_view key) const {
  if constexpr (std::is_same_v<T, Duration>) {
    const toml::node& n = node(key);
    if (!n.is_string()) fail(key, fmt::format("must be a duration such as \"10s\", not {}", type_name(n)));
    const std::string text = n.as_string()->get();
    try {
      return parse_duration(text);
    } catch (const Error& e) {
      fail(key, fmt::format("is not a valid duration: {}", e.what()));
    }
  } else if constexpr (std::is_same_v<T, int>) {
    const std::int64_t v = get<std::int64_t>(key);
    if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) fail(key, "is out of range");
    return static_cast<int>(v);
  } else if constexpr (std::is_same_v<T, std::vector<std::string>> || std::is_same_v<T, std::vector<double>> ||
                       std::is_same_v<T, std::vector<std::int64_t>>) {
    using Element = typename T::value_type;
    const toml::node& n = node(key);
    const toml::array* array = n.as_array();
    if (array == nullptr)
      fail(key, fmt::format("must be an array of {}s, not {}",
                            Convert<Element>::expected.substr(Convert<Element>::expected.find(' ') + 1), type_name(n)));
    T out;
    for (std::size_t i = 0; i < array->size(); ++i) {
      auto v = Convert<Element>::from(*array->get(i));
      if (!v)
        config_error(array->get(i)->source(), fmt::format("{}: '{}' element {} must be {}, not {}", what_, key, i,
                                                          Convert<Element>::expected, type_name(*array->get(i))));
      out.push_back(std::move(*v));
    }
    return out;
  } else {
    const toml::node& n = node(key);
    auto v = Convert<T>::from(n);
    if (!v) fail(key, fmt::format("must be {}, not {}", Convert<T>::expected, type_name(n)));
    return std::move(*v);
  }
}

template <class T>
std::optional<T> ConfigTable::get_optional(std::string_view key) const {
  known_.insert(std::string(key));
  if (!table_->contains(key)) return std::nullopt;
  return get<T>(key);
}

#define VECUSIM_CONFIG_TYPE(T)                            \
  template T ConfigTable::get<T>(std::string_view) const; \
  template std::optional<T> ConfigTable::get_optional<T>(std::string_view) const;
VECUSIM_CONFIG_TYPE(double)
VECUSIM_CONFIG_TYPE(std::int64_t)
VECUSIM_CONFIG_TYPE(int)
VECUSIM_CONFIG_TYPE(bool)
VECUSIM_CONFIG_TYPE(std::string)
VECUSIM_CONFIG_TYPE(Duration)
VECUSIM_CONFIG_TYPE(std::vector<std::string>)
VECUSIM_CONFIG_TYPE(std::vector<double>)
VECUSIM_CONFIG_TYPE(std::vector<std::int64_t>)
#undef VECUSIM_CONFIG_TYPE

std::filesystem::path ConfigTable::get_path(std::string_view key) const {
  std::filesystem::path p = get<std::string>(key);
  if (p.is_relative()) {
    const auto& where = source(key);
    if (where.path && std::filesystem::exists(*where.path)) p = std::filesystem::path(*where.path).parent_path() / p;
  }
  return p.lexically_normal();
}

std::optional<std::filesystem::path> ConfigTable::get_optional_path(std::string_view key) const {
  known_.insert(std::string(key));
  if (!table_->contains(key)) return std::nullopt;
  return get_path(key);
}

std::size_t ConfigTable::choice(std::string_view key, std::initializer_list<std::string_view> allowed,
                                std::optional<std::size_t> fallback) const {
  known_.insert(std::string(key));
  if (!table_->contains(key)) {
    if (fallback) return *fallback;
    node(key);  // throws "missing key"
  }
  const std::string value = get<std::string>(key);
  std::size_t i = 0;
  for (std::string_view a : allowed) {
    if (a == value) return i;
    ++i;
  }
  std::string list;
  for (std::string_view a : allowed) list += fmt::format("{}'{}'", list.empty() ? "" : ", ", a);
  std::vector<std::string> names(allowed.begin(), allowed.end());
  std::string hint;
  if (auto near = closest_match(value, names)) hint = fmt::format("; did you mean '{}'?", *near);
  fail(key, fmt::format("is '{}', which is not one of {}{}", value, list, hint));
}

ConfigTable ConfigTable::table(std::string_view key) const {
  const toml::node& n = node(key);
  const toml::table* t = n.as_table();
  if (t == nullptr) fail(key, fmt::format("must be a table, not {}", type_name(n)));
  return ConfigTable(*t, child_name(key), path_.empty() ? std::string(key) : fmt::format("{}.{}", path_, key));
}

std::optional<ConfigTable> ConfigTable::optional_table(std::string_view key) const {
  known_.insert(std::string(key));
  if (!table_->contains(key)) return std::nullopt;
  return table(key);
}

std::vector<ConfigTable> ConfigTable::tables(std::string_view key) const {
  known_.insert(std::string(key));
  std::vector<ConfigTable> out;
  if (!table_->contains(key)) return out;
  const toml::node& n = node(key);
  const toml::array* array = n.as_array();
  if (array == nullptr) fail(key, fmt::format("must be an array of tables ([[{}]]), not {}", key, type_name(n)));
  for (std::size_t i = 0; i < array->size(); ++i) {
    const toml::table* t = array->get(i)->as_table();
    if (t == nullptr)
      config_error(array->get(i)->source(), fmt::format("{}: '{}' element {} must be a table, not {}", what_, key, i,
                                                        type_name(*array->get(i))));
    // Named by key and element; the module may name the parent too (path() helps).
    const std::string path = path_.empty() ? std::string(key) : fmt::format("{}.{}", path_, key);
    std::string label = fmt::format("[[{}]] #{}", key, i + 1);
    if (auto name = t->get_as<std::string>("name")) label = fmt::format("[[{}]] '{}'", key, name->get());
    out.emplace_back(*t, std::move(label), path);
  }
  return out;
}

void ConfigTable::finish() const {
  ErrorList errors;
  finish(errors);
  errors.throw_if_any();
}

void ConfigTable::finish(ErrorList& errors) const {
  const std::vector<std::string> known(known_.begin(), known_.end());
  for (const auto& [key, value] : *table_) {
    if (known_.contains(key.str())) continue;
    const toml::source_region& where = key.source().path ? key.source() : value.source();
    std::string message = fmt::format("{}: unknown key '{}'", what_, key.str());
    if (auto near = closest_match(key.str(), known)) message += fmt::format("; did you mean '{}'?", *near);
    errors.add(where, message);
  }
}

std::string unknown_kind_of(std::string_view what, std::string_view kind,
                            const std::vector<std::pair<std::string, std::string>>& kinds) {
  if (kinds.empty()) return fmt::format("is '{}', but this build has no {} kinds", kind, what);
  std::vector<std::string> names;
  for (const auto& [name, description] : kinds) names.push_back(name);
  std::string text = fmt::format("is '{}', which is not a {} kind", kind, what);
  const auto near = closest_match(kind, names);
  text += near ? fmt::format("; did you mean '{}'? The kinds are:", *near) : std::string(". The kinds are:");
  for (const auto& [name, description] : kinds) text += fmt::format("\n  {:<16} {}", name, description);
  return text;
}

TimeWindow read_window(const ConfigTable& entry) {
  TimeWindow window;
  if (const auto from = entry.get_optional<Duration>("from")) {
    entry.require(*from >= Duration::zero(), "from", "must not be negative");
    window.from = time_zero + *from;
  }
  if (const auto until = entry.get_optional<Duration>("until")) {
    entry.require(time_zero + *until > window.from, "until",
                  fmt::format("is {}, which is not after 'from' ({})", format(*until), format(window.from)));
    window.until = time_zero + *until;
  }
  return window;
}

}  // namespace vecusim
