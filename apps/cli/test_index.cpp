#include "test_index.hpp"

#include <cctype>

#include <fmt/format.h>

#include "test_runner.hpp"

namespace vecusim::cli {
namespace {

std::string html(std::string_view text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// A relative link to `file`: every byte but the unreserved ones and '/' percent-encoded, so
// that a name with blanks, '#' or '?' still leads to its folder.
std::string href(const std::filesystem::path& relative) {
  std::string out;
  for (const char c : relative.generic_string()) {
    const auto u = static_cast<unsigned char>(c);
    if (std::isalnum(u) || c == '-' || c == '_' || c == '.' || c == '~' || c == '/')
      out += c;
    else
      out += fmt::format("%{:02X}", u);
  }
  return out;
}

std::string badge(Verdict v) { return fmt::format("<span class=\"v {0}\">{0}</span>", to_string(v)); }

// The anchor of a scenario's section: its position, as names may hold anything.
std::string anchor(std::size_t index) { return fmt::format("s{}", index + 1); }

std::string links(const TestCaseResult& r, const std::filesystem::path& index_dir) {
  std::string out;
  for (const char* name : {"report.html", "summary.json", run_log_name}) {
    const std::filesystem::path file = r.run_dir / name;
    std::error_code ec;
    if (!std::filesystem::exists(file, ec)) continue;
    const std::filesystem::path relative = file.lexically_proximate(index_dir);
    out += fmt::format(" <a href=\"{}\">{}</a>", html(href(relative)), name);
  }
  return out.empty() ? "" : fmt::format("<p class=\"links\">{}</p>\n", out);
}

std::string section(const TestCaseResult& r, std::size_t index, const std::filesystem::path& index_dir) {
  std::string out =
      fmt::format("<section id=\"{}\">\n<h2>{} {}</h2>\n", anchor(index), badge(r.verdict()), html(r.scenario));
  out += fmt::format("<p class=\"file\">{} &middot; {:.2f} s</p>\n", html(r.file.generic_string()), r.wall_time_s);
  out += links(r, index_dir);
  if (r.run_error) out += fmt::format("<pre class=\"error\">{}</pre>\n", html(*r.run_error));
  if (!r.checks.empty()) {
    out += "<table>\n<tr><th>check</th><th>kind</th><th>verdict</th><th>message</th></tr>\n";
    for (const CheckResult& c : r.checks) {
      std::string message = html(c.message);
      if (!c.details.empty()) message += fmt::format("<pre>{}</pre>", html(c.details));
      out += fmt::format("<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n", html(c.name), html(c.kind),
                         badge(c.verdict), message);
    }
    out += "</table>\n";
  }
  return out + "</section>\n";
}

constexpr const char* style = R"(body { font: 14px/1.4 sans-serif; margin: 2em; color: #222; }
h1 { font-size: 1.4em; } h2 { font-size: 1.15em; margin: 1.5em 0 0.3em; }
table { border-collapse: collapse; margin: 0.5em 0; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.6em; text-align: left; vertical-align: top; }
th { background: #f3f3f3; } td.n { text-align: right; }
.v { display: inline-block; min-width: 3.5em; padding: 0 0.4em; border-radius: 3px; color: #fff;
     font-weight: bold; text-align: center; text-transform: uppercase; font-size: 0.85em; }
.v.pass { background: #2e7d32; } .v.fail { background: #c62828; } .v.error { background: #6a1b9a; }
.file { color: #666; margin: 0; } .links a { margin-right: 1em; }
pre { margin: 0.3em 0 0; white-space: pre-wrap; font-size: 0.9em; }
pre.error { color: #6a1b9a; }
@media print { a { color: inherit; } }
)";

}  // namespace

std::string index_html(const std::vector<TestCaseResult>& results, const std::filesystem::path& index_dir) {
  const Tally total = tally(results);
  std::string out = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  out += "<title>vecusim test</title>\n<style>\n";
  out += style;
  out += "</style>\n</head>\n<body>\n<h1>vecusim test</h1>\n";
  out += fmt::format("<p>{} scenarios, {} tests: {} passed, {} failed, {} error</p>\n", results.size(), total.total(),
                     total.passed, total.failed, total.errors);
  out +=
      "<table>\n<tr><th>scenario</th><th>tests</th><th>passed</th><th>failed</th><th>error</th>"
      "<th>verdict</th></tr>\n";
  for (std::size_t i = 0; i < results.size(); ++i) {
    const TestCaseResult& r = results[i];
    const Tally t = tally(r);
    out += fmt::format(
        "<tr><td><a href=\"#{}\">{}</a></td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td>"
        "<td class=\"n\">{}</td><td>{}</td></tr>\n",
        anchor(i), html(r.scenario), t.total(), t.passed, t.failed, t.errors, badge(r.verdict()));
  }
  out += "</table>\n";
  for (std::size_t i = 0; i < results.size(); ++i) out += section(results[i], i, index_dir);
  return out + "</body>\n</html>\n";
}

}  // namespace vecusim::cli
