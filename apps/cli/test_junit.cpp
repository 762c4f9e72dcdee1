#include "test_junit.hpp"

#include <sstream>

#include <fmt/format.h>
#include <pugixml.hpp>

namespace vecusim::cli {
namespace {

std::string seconds(double s) { return fmt::format("{:.3f}", s); }

std::string first_line(const std::string& text) { return text.substr(0, text.find('\n')); }

// XML 1.0 has no way to write most control characters (a plug-in's message might hold an
// escape sequence): each becomes "\xNN", so that the file stays well-formed.
std::string xml_text(const std::string& text) {
  std::string out;
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 && c != '\n' && c != '\t' && c != '\r')
      out += fmt::format("\\x{:02x}", u);
    else
      out += c;
  }
  return out;
}

void add_outcome(pugi::xml_node testcase, const char* element, const std::string& message, const std::string& type,
                 const std::string& details) {
  pugi::xml_node node = testcase.append_child(element);
  node.append_attribute("message") = xml_text(first_line(message)).c_str();
  node.append_attribute("type") = xml_text(type).c_str();
  // The whole message (a load error has a line per error), then the details.
  std::string text = message;
  if (!details.empty()) text += (text.empty() ? "" : "\n") + details;
  if (!text.empty()) node.append_child(pugi::node_pcdata).set_value(xml_text(text).c_str());
}

void add_check(pugi::xml_node suite, const TestCaseResult& result, const CheckResult& check) {
  pugi::xml_node testcase = suite.append_child("testcase");
  testcase.append_attribute("name") = xml_text(check.name).c_str();
  testcase.append_attribute("classname") = result.scenario.c_str();
  testcase.append_attribute("time") = seconds(check.wall_time_s).c_str();
  if (check.verdict == Verdict::fail) add_outcome(testcase, "failure", check.message, check.kind, check.details);
  if (check.verdict == Verdict::error) add_outcome(testcase, "error", check.message, check.kind, check.details);
}

void add_property(pugi::xml_node properties, const char* name, const std::string& value) {
  pugi::xml_node p = properties.append_child("property");
  p.append_attribute("name") = name;
  p.append_attribute("value") = xml_text(value).c_str();
}

void add_counts(pugi::xml_node node, const Tally& t) {
  node.append_attribute("tests") = static_cast<unsigned long long>(t.total());
  node.append_attribute("failures") = static_cast<unsigned long long>(t.failed);
  node.append_attribute("errors") = static_cast<unsigned long long>(t.errors);
}

void add_suite(pugi::xml_node root, const TestCaseResult& result, const JunitOptions& options) {
  pugi::xml_node suite = root.append_child("testsuite");
  suite.append_attribute("name") = result.scenario.c_str();
  add_counts(suite, tally(result));
  suite.append_attribute("skipped") = 0;
  suite.append_attribute("time") = seconds(result.wall_time_s).c_str();
  if (!result.started_at.empty()) suite.append_attribute("timestamp") = result.started_at.c_str();
  if (!options.hostname.empty()) suite.append_attribute("hostname") = options.hostname.c_str();

  pugi::xml_node properties = suite.append_child("properties");
  add_property(properties, "scenario_file", result.file.generic_string());
  if (!result.trace_hash.empty()) add_property(properties, "trace_hash", result.trace_hash);

  if (result.run_error) {
    pugi::xml_node testcase = suite.append_child("testcase");
    testcase.append_attribute("name") = result.scenario.c_str();
    testcase.append_attribute("classname") = result.scenario.c_str();
    testcase.append_attribute("time") = seconds(result.wall_time_s).c_str();
    add_outcome(testcase, "error", *result.run_error, "run", "");
  }
  for (const CheckResult& check : result.checks) add_check(suite, result, check);
}

}  // namespace

std::string junit_xml(const std::vector<TestCaseResult>& results, const JunitOptions& options) {
  pugi::xml_document doc;
  pugi::xml_node declaration = doc.append_child(pugi::node_declaration);
  declaration.append_attribute("version") = "1.0";
  declaration.append_attribute("encoding") = "UTF-8";

  pugi::xml_node root = doc.append_child("testsuites");
  root.append_attribute("name") = "vecusim";
  add_counts(root, tally(results));
  double time = 0;
  for (const TestCaseResult& r : results) time += r.wall_time_s;
  root.append_attribute("time") = seconds(time).c_str();
  for (const TestCaseResult& r : results) add_suite(root, r, options);

  std::ostringstream out;
  doc.save(out, "  ", pugi::format_default, pugi::encoding_utf8);
  return out.str();
}

}  // namespace vecusim::cli
