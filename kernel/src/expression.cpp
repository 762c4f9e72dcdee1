#include "vecusim/expression.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

#include <fmt/format.h>
#include <muParser.h>

#include "plain_condition.hpp"

#include "vecusim/error.hpp"

namespace vecusim {

namespace {

constexpr const char* name_chars = "0123456789_.abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ";

bool is_name_char(char c) noexcept { return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '.'; }

// A name token: what starts with a letter or '_' and goes on with name characters. A
// number ("1.5", "2e3") starts with a digit or '.', so it is not one.
struct Name {
  std::size_t offset;
  std::string_view text;
};
std::vector<Name> names_in(std::string_view text) {
  std::vector<Name> names;
  for (std::size_t i = 0; i < text.size();) {
    const char c = text[i];
    if (std::isalpha(static_cast<unsigned char>(c)) != 0 || c == '_') {
      std::size_t j = i;
      while (j < text.size() && is_name_char(text[j])) ++j;
      names.push_back({i, text.substr(i, j - i)});
      i = j;
    } else if (std::isdigit(static_cast<unsigned char>(c)) != 0 || c == '.') {
      // A number, with its exponent: "1e-3" must not leave "e" as a name.
      std::size_t j = i;
      while (j < text.size() && (is_name_char(text[j]) ||
                                 ((text[j] == '-' || text[j] == '+') && (text[j - 1] == 'e' || text[j - 1] == 'E'))))
        ++j;
      i = j;
    } else {
      ++i;
    }
  }
  return names;
}

// The words muparser does not know, as the operators it knows, of the same length, so that
// an offset in what muparser reads is the offset in what the user wrote.
std::string with_operators(std::string_view text) {
  std::string out(text);
  for (const Name& n : names_in(text)) {
    const char* op = n.text == "and" ? "&& " : n.text == "or" ? "||" : n.text == "not" ? "!  " : nullptr;
    if (op != nullptr) out.replace(n.offset, n.text.size(), op);
  }
  return out;
}

double logical_not(double x) { return x == 0.0 ? 1.0 : 0.0; }

void set_up(mu::Parser& parser) {
  parser.DefineNameChars(name_chars);
  parser.DefineInfixOprt("!", logical_not);
  parser.DefineConst("true", 1.0);
  parser.DefineConst("false", 0.0);
}

// Names that the expression uses as variables: every name that is no function or constant.
bool is_word(std::string_view name) { return name == "and" || name == "or" || name == "not"; }

// muparser says "Unexpected token "x" found at position 3."; the position is given apart.
std::string problem_text(const mu::Parser::exception_type& e) {
  std::string message = e.GetMsg();
  if (const auto at = message.find(" at position"); at != std::string::npos) message.erase(at);
  if (const auto found = message.find(" found"); found != std::string::npos) message.erase(found);
  while (!message.empty() && (message.back() == '.' || message.back() == ' ')) message.pop_back();
  if (!message.empty()) message.front() = static_cast<char>(std::tolower(static_cast<unsigned char>(message.front())));
  return message;
}

}  // namespace

struct Expression::Impl {
  bool one_signal = false;                      // the text is one signal's name: no muparser needed
  std::optional<detail::PlainCondition> plain;  // the text has the plain shape: no muparser needed
  mu::Parser parser;
  std::string text;
  std::vector<SignalId> ids;  // for reads()
};

double Expression::value() const {
  if (impl_->one_signal) return reads_[0].value;
  if (impl_->plain) return impl_->plain->evaluate(reads_);
  try {
    return impl_->parser.Eval();
  } catch (const mu::Parser::exception_type&) {
    return std::nan("");  // compiled and checked already: muparser has no error left to raise
  }
}

std::optional<Expression::Problem> Expression::problem(std::string_view text, const SignalStore& signals,
                                                       const NameFilter& stands_for_signal) {
  if (std::all_of(text.begin(), text.end(), [](char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; }))
    return Problem{0, "is empty"};
  // Names first: "no signal 'x'; did you mean 'y'?" says more than muparser's "unexpected token".
  mu::Parser parser;
  set_up(parser);
  for (const Name& n : names_in(text)) {
    if (is_word(n.text) || n.text == "true" || n.text == "false") continue;
    const std::string name(n.text);
    if (parser.GetFunDef().count(name) != 0) continue;
    const auto after = text.find_first_not_of(' ', n.offset + n.text.size());
    if (after != std::string_view::npos && text[after] == '(')
      return Problem{n.offset,
                     fmt::format("'{}' is no function (functions: abs, min, max, sign, sqrt, exp, log, ...)", name)};
    if (!signals.find(name) && !(stands_for_signal && stands_for_signal(name)))
      return Problem{n.offset, signals.why_not_a_signal(name)};
  }
  try {
    double dummy = 0;
    for (const Name& n : names_in(text))
      if (signals.find(n.text) || (stands_for_signal && stands_for_signal(n.text)))
        parser.DefineVar(std::string(n.text), &dummy);
    parser.SetExpr(with_operators(text));
    parser.Eval();
  } catch (const mu::Parser::exception_type& e) {
    return Problem{std::min<std::size_t>(static_cast<std::size_t>(std::max(0, e.GetPos())), text.size()),
                   problem_text(e)};
  }
  return std::nullopt;
}

Expression::Expression(std::string_view text, const SignalStore& signals) : impl_(std::make_unique<Impl>()) {
  if (const auto p = problem(text, signals))
    throw Error(errc::bad_value, fmt::format("expression '{}': {}", text, p->message));
  impl_->text = std::string(text);
  signals_ = &signals;
  set_up(impl_->parser);
  for (const Name& n : names_in(text)) {
    const auto id = signals.find(n.text);
    if (!id || std::find(impl_->ids.begin(), impl_->ids.end(), *id) != impl_->ids.end()) continue;
    impl_->ids.push_back(*id);
    reads_.push_back({id->index, signals.info(*id).type, 0, 0.0});
  }
  for (std::size_t i = 0; i < reads_.size(); ++i)
    impl_->parser.DefineVar(signals.info(impl_->ids[i]).name, &reads_[i].value);
  impl_->parser.SetExpr(with_operators(text));
  const auto first = text.find_first_not_of(' ');
  const auto end = text.find_last_not_of(' ');
  impl_->one_signal = impl_->ids.size() == 1 && first != std::string_view::npos &&
                      text.substr(first, end - first + 1) == signals.info(impl_->ids[0]).name;
  if (!impl_->one_signal)
    impl_->plain = detail::PlainCondition::parse(text, [&](std::string_view name) -> std::optional<int> {
      for (std::size_t i = 0; i < impl_->ids.size(); ++i)
        if (signals.info(impl_->ids[i]).name == name) return static_cast<int>(i);
      return std::nullopt;
    });
}

Expression::~Expression() = default;
Expression::Expression(Expression&&) noexcept = default;
Expression& Expression::operator=(Expression&&) noexcept = default;

std::span<const SignalId> Expression::reads() const noexcept { return impl_->ids; }

const std::string& Expression::text() const noexcept { return impl_->text; }

std::string Expression::values() const {
  std::string out;
  update();
  for (const Read& r : reads_) {
    const PortInfo& info = signals_->info(SignalId{r.slot});
    if (!out.empty()) out += ", ";
    // Six digits say what a message needs; an integer's exact value is more.
    if (info.type == SignalType::real)
      out += fmt::format("{} = {:.6g}", info.name, r.value);
    else
      out += fmt::format("{} = {}", info.name, static_cast<std::int64_t>(r.value));
    if (!info.unit.empty()) out += fmt::format(" {}", info.unit);
  }
  return out;
}

namespace {

[[noreturn]] void fail_at(const ConfigTable& entry, std::string_view key, const std::string& text,
                          const Expression::Problem& p) {
  // Into the string where the file has it as it is (one line, no escapes): the opening quote
  // and then the text, character for character.
  toml::source_region where = entry.source(key);
  const bool verbatim = where.begin.line == where.end.line && where.end.column > where.begin.column &&
                        static_cast<std::size_t>(where.end.column - where.begin.column) == text.size() + 2;
  if (verbatim) where.begin.column = static_cast<toml::source_index>(where.begin.column + 1 + p.offset);
  config_error(where, fmt::format("{}: '{}' {}", entry.what(), key, p.message));
}

}  // namespace

Expression compile_at(const ConfigTable& entry, std::string_view key, const SignalStore& signals) {
  const std::string text = entry.get<std::string>(key);
  if (const auto p = Expression::problem(text, signals)) fail_at(entry, key, text, *p);
  return Expression(text, signals);
}

std::optional<Expression> compile_at(const ConfigTable& entry, std::string_view key, const SignalStore& signals,
                                     const Expression::NameFilter& stands_for_signal) {
  const std::string text = entry.get<std::string>(key);
  if (const auto p = Expression::problem(text, signals, stands_for_signal)) fail_at(entry, key, text, *p);
  for (const Name& n : names_in(text))
    if (!signals.find(n.text) && stands_for_signal && stands_for_signal(n.text)) return std::nullopt;
  return Expression(text, signals);
}

}  // namespace vecusim
