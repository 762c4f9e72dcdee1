#include "checks_section.hpp"

#include <algorithm>
#include <cctype>
#include <optional>

#include <fmt/format.h>

namespace vecusim::report {
namespace {

// summary.json may have been written or edited by hand, so every field is read for what it
// is: a missing or odd one shows as "-" or is left out, and the page is still made.
std::string text_of(const nlohmann::json& object, const char* key) {
  const auto it = object.find(key);
  return it != object.end() && it->is_string() ? it->get<std::string>() : std::string();
}

// As `vecusim test` names it (apps/cli/test_suite.cpp).
std::string name_of(const nlohmann::json& check, std::size_t index) {
  std::string name = text_of(check, "name");
  return name.empty() ? fmt::format("check #{}", index + 1) : name;
}

std::optional<double> number_of(const nlohmann::json& object, const char* key) {
  const auto it = object.find(key);
  return it != object.end() && it->is_number() ? std::optional(it->get<double>()) : std::nullopt;
}

std::vector<double> times_of(const nlohmann::json& check) {
  std::vector<double> times;
  if (const auto it = check.find("violation_times_s"); it != check.end() && it->is_array())
    for (const auto& t : *it)
      if (t.is_number()) times.push_back(t.get<double>());
  return times;
}

// How a verdict shows: a word first, so that it reads the same printed in greyscale; the
// colour and the border style (solid, double, dashed) only repeat it.
struct Look {
  std::string word;
  const char* colour;
  const char* border;
};

Look look(std::string_view verdict) {
  if (verdict == "pass") return {"PASS", "#1a7f37", "solid"};
  if (verdict == "fail") return {"FAIL", "#c62828", "double"};
  std::string word(verdict.empty() ? "error" : verdict);
  std::transform(word.begin(), word.end(), word.begin(), [](unsigned char c) { return std::toupper(c); });
  return {escape_html(word), "#8a4b00", "dashed"};  // error, or a verdict this page does not know
}

int rank(std::string_view verdict) { return verdict == "pass" ? 0 : verdict == "fail" ? 1 : 2; }

const nlohmann::json* checks_of(const nlohmann::json& summary) {
  const auto it = summary.find("checks");
  return it != summary.end() && it->is_array() && !it->empty() ? &*it : nullptr;
}

std::string row(const nlohmann::json& check, std::size_t index) {
  if (!check.is_object())
    return fmt::format(
        "<tr id=\"{}\"><td style=\"color:#8a4b00;font-weight:bold\">ERROR</td><td>check #{}</td><td></td>"
        "<td>this entry of summary.json &quot;checks&quot; is not an object</td><td class=\"num\">-</td>"
        "<td class=\"num\">-</td></tr>\n",
        check_anchor(index), index + 1);
  const Look l = look(text_of(check, "verdict"));
  const auto violations = check.find("violations");
  const bool counted = violations != check.end() && violations->is_number_integer();
  const auto first = number_of(check, "first_violation_s");
  return fmt::format(
      "<tr id=\"{}\"><td style=\"color:{};font-weight:bold\">{}</td><td>{}</td><td>{}</td><td>{}</td>"
      "<td class=\"num\">{}</td><td class=\"num\">{}</td></tr>\n",
      check_anchor(index), l.colour, l.word, escape_html(name_of(check, index)), escape_html(text_of(check, "kind")),
      escape_html(text_of(check, "message")), counted ? violations->dump() : "-",
      first ? fmt::format("{}", *first) : "-");  // exact: a check's times are to the ns
}

}  // namespace

std::string check_anchor(std::size_t index) { return fmt::format("check-{}", index + 1); }

std::string checks_section(const nlohmann::json& summary) {
  const nlohmann::json* checks = checks_of(summary);
  if (!checks) return {};
  std::size_t counts[3] = {0, 0, 0};  // pass, fail, error
  std::string rows;
  for (std::size_t i = 0; i < checks->size(); ++i) {
    const nlohmann::json& c = (*checks)[i];
    ++counts[c.is_object() ? rank(text_of(c, "verdict")) : 2];
    rows += row(c, i);
  }
  // The run's verdict as summary.json gives it; else the worst of its checks', as the run
  // would have said.
  std::string verdict = text_of(summary, "verdict");
  if (verdict.empty()) verdict = counts[2] > 0 ? "error" : counts[1] > 0 ? "fail" : "pass";
  const Look l = look(verdict);
  return fmt::format(
      "<h2 id=\"checks\">Checks</h2>\n<p><span class=\"verdict\" style=\"display:inline-block;padding:2px 12px;"
      "font-size:1.4em;font-weight:bold;color:{0};border:3px {1} {0}\">{2}</span> {3} check{8}: {4} pass, {5} fail, "
      "{6} error.</p>\n<table>\n<tr><th>verdict</th><th>name</th><th>kind</th><th>message</th><th>violations</th>"
      "<th>first violation [s]</th></tr>\n{7}</table>\n",
      l.colour, l.border, l.word, checks->size(), counts[0], counts[1], counts[2], rows,
      checks->size() == 1 ? "" : "s");
}

std::vector<CheckMark> check_marks(const nlohmann::json& summary) {
  std::vector<CheckMark> marks;
  const nlohmann::json* checks = checks_of(summary);
  if (!checks) return marks;
  for (std::size_t i = 0; i < checks->size(); ++i) {
    const nlohmann::json& c = (*checks)[i];
    if (!c.is_object() || text_of(c, "verdict") != "fail") continue;
    CheckMark m{check_anchor(i), name_of(c, i), times_of(c), 0, {}};
    if (m.times_s.empty()) continue;
    m.violations = m.times_s.size();
    if (const auto n = c.find("violations"); n != c.end() && n->is_number_unsigned())
      m.violations = std::max(m.violations, n->get<std::uint64_t>());
    if (const auto reads = c.find("reads"); reads != c.end() && reads->is_array())
      for (const auto& r : *reads)
        if (r.is_string()) m.reads.push_back(r.get<std::string>());
    marks.push_back(std::move(m));
  }
  return marks;
}

ChartMarks chart_marks(std::span<const CheckMark> marks, std::string_view signal) {
  ChartMarks out;
  std::string listed;
  for (const CheckMark& m : marks) {
    if (std::find(m.reads.begin(), m.reads.end(), signal) == m.reads.end()) continue;
    for (double t : m.times_s) out.markers.push_back({t, fmt::format("{}: violation at {} s", m.name, t)});
    listed += fmt::format("{}<a href=\"#{}\">{}</a> ({})", listed.empty() ? "" : "; ", m.anchor, escape_html(m.name),
                          m.violations > m.times_s.size()
                              ? fmt::format("the first {} of {} violations", m.times_s.size(), m.violations)
                              : fmt::format("{} violation{}", m.violations, m.violations == 1 ? "" : "s"));
  }
  if (!listed.empty())
    out.caption_html = fmt::format("<figcaption class=\"note\">Dashed lines: violations of {}.</figcaption>", listed);
  return out;
}

}  // namespace vecusim::report
