#include "plain_condition.hpp"

#include <cctype>
#include <cstdlib>
#include <string>

namespace vecusim::detail {
namespace {

struct Token {
  enum Kind { name, number, compare, conjunction, disjunction, plus, minus, end, other } kind = end;
  std::string_view text;
  double number_value = 0.0;
};

bool name_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) != 0 || c == '_'; }
bool name_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '.'; }

std::vector<Token> tokens_of(std::string_view s) {
  std::vector<Token> out;
  std::size_t i = 0;
  while (i < s.size()) {
    const char c = s[i];
    if (c == ' ' || c == '\t') {
      ++i;
      continue;
    }
    if (name_start(c)) {
      std::size_t j = i;
      while (j < s.size() && name_char(s[j])) ++j;
      const std::string_view w = s.substr(i, j - i);
      out.push_back({w == "and" ? Token::conjunction : w == "or" ? Token::disjunction : Token::name, w, 0.0});
      i = j;
    } else if (std::isdigit(static_cast<unsigned char>(c)) != 0 || c == '.') {
      const std::string text(s.substr(i));
      char* end = nullptr;
      const double v = std::strtod(text.c_str(), &end);
      const std::size_t n = static_cast<std::size_t>(end - text.c_str());
      if (n == 0 || (i + n < s.size() && name_char(s[i + n]))) return {{Token::other, {}, 0.0}};
      out.push_back({Token::number, s.substr(i, n), v});
      i += n;
    } else {
      const std::string_view two = s.substr(i, 2);
      if (two == "<=" || two == ">=" || two == "==" || two == "!=") {
        out.push_back({Token::compare, two, 0.0});
        i += 2;
      } else if (two == "&&" || two == "||") {
        out.push_back({two == "&&" ? Token::conjunction : Token::disjunction, two, 0.0});
        i += 2;
      } else if (c == '<' || c == '>') {
        out.push_back({Token::compare, s.substr(i, 1), 0.0});
        ++i;
      } else if (c == '+' || c == '-') {
        out.push_back({c == '+' ? Token::plus : Token::minus, s.substr(i, 1), 0.0});
        ++i;
      } else {
        return {{Token::other, {}, 0.0}};
      }
    }
  }
  out.push_back({Token::end, {}, 0.0});
  return out;
}

}  // namespace

std::optional<PlainCondition> PlainCondition::parse(
    std::string_view text, const std::function<std::optional<int>(std::string_view)>& read_of) {
  const std::vector<Token> t = tokens_of(text);
  std::size_t i = 0;
  // operand := [-] (name | number) [(+|-) number]
  const auto operand = [&](Operand& o) {
    double sign = 1.0;
    if (t[i].kind == Token::minus) {
      sign = -1.0;
      ++i;
    }
    if (t[i].kind == Token::number) {
      o.number = sign * t[i].number_value;
    } else if (t[i].kind == Token::name && sign > 0) {
      if (t[i].text == "true" || t[i].text == "false") {
        o.number = t[i].text == "true" ? 1.0 : 0.0;
      } else {
        const auto read = read_of(t[i].text);
        if (!read) return false;
        o.read = *read;
      }
    } else {
      return false;
    }
    ++i;
    if ((t[i].kind == Token::plus || t[i].kind == Token::minus) && t[i + 1].kind == Token::number) {
      o.offset = (t[i].kind == Token::plus ? 1.0 : -1.0) * t[i + 1].number_value;
      i += 2;
    }
    return true;
  };
  PlainCondition c;
  c.any_of_.emplace_back();
  for (;;) {
    Comparison cmp{};
    if (!operand(cmp.a) || t[i].kind != Token::compare) return std::nullopt;
    const std::string_view op = t[i++].text;
    cmp.op = op == "<"    ? Compare::lt
             : op == "<=" ? Compare::le
             : op == ">"  ? Compare::gt
             : op == ">=" ? Compare::ge
             : op == "==" ? Compare::eq
                          : Compare::ne;
    if (!operand(cmp.b)) return std::nullopt;
    c.any_of_.back().push_back(cmp);
    if (t[i].kind == Token::end) return c;
    if (t[i].kind == Token::disjunction)
      c.any_of_.emplace_back();
    else if (t[i].kind != Token::conjunction)
      return std::nullopt;
    ++i;
  }
}

}  // namespace vecusim::detail
