#include "test_collect.hpp"

#include <algorithm>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include <fmt/format.h>

#include "vecusim/error.hpp"
#include "vecusim/scenario.hpp"

namespace vecusim::cli {
namespace {

bool has_checks(const Scenario& scenario) {
  const toml::array* checks = scenario.table().get_as<toml::array>("check");
  return checks != nullptr && !checks->empty();
}

// For a file that does not load: does its own text declare checks? It may be TOML that
// does not parse, so the text is searched for the table header rather than parsed.
bool declares_checks(const std::filesystem::path& file) {
  std::ifstream in(file);
  const std::regex header(R"(^\s*\[\[\s*check\s*\]\])");
  std::string line;
  while (std::getline(in, line))
    if (std::regex_search(line, header)) return true;
  return false;
}

// Every *.toml file under `dir`, hidden folders and files left out (.git, editors' files).
std::vector<std::filesystem::path> toml_files_under(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> files;
  auto it = std::filesystem::recursive_directory_iterator(dir);
  for (; it != std::filesystem::recursive_directory_iterator(); ++it) {
    const std::string name = it->path().filename().string();
    if (name.starts_with(".")) {
      if (it->is_directory()) it.disable_recursion_pending();
      continue;
    }
    if (it->is_regular_file() && it->path().extension() == ".toml") files.push_back(it->path());
  }
  return files;
}

struct Candidate {
  std::filesystem::path file;
  bool named;  // on the command line, not found in a folder
};

// The test case of one file, or nullopt when it is none.
std::optional<TestScenario> look_at(const Candidate& candidate, const std::vector<std::string>& overrides) {
  // Checks or not is decided without the overrides: an override meant for other scenarios
  // must not make a file that is not a test case fail.
  std::optional<Scenario> plain;
  try {
    plain = Scenario::load(candidate.file);
  } catch (const Error& e) {
    if (candidate.named) throw;
    if (!declares_checks(candidate.file)) return std::nullopt;
    return TestScenario{candidate.file, candidate.file.stem().string(), e.what()};
  }
  if (!has_checks(*plain)) return std::nullopt;
  if (!candidate.named && !plain->table().contains("simulation")) return std::nullopt;  // a part others include
  try {
    // The name is checked here too: it must be one plain folder name.
    if (overrides.empty()) return TestScenario{candidate.file, plain->name(), std::nullopt};
    return TestScenario{candidate.file, Scenario::load(candidate.file, overrides).name(), std::nullopt};
  } catch (const Error& e) {
    if (candidate.named) throw;
    return TestScenario{candidate.file, candidate.file.stem().string(), e.what()};
  }
}

std::string list_of(const std::vector<std::filesystem::path>& paths) {
  std::string text;
  for (const auto& p : paths) text += (text.empty() ? "" : ", ") + p.string();
  return text;
}

}  // namespace

std::vector<TestScenario> collect_test_scenarios(const std::vector<std::filesystem::path>& paths,
                                                 const std::vector<std::string>& overrides) {
  std::vector<Candidate> candidates;
  for (const std::filesystem::path& path : paths) {
    std::error_code ec;
    const auto status = std::filesystem::status(path, ec);
    if (!std::filesystem::exists(status))
      throw Error(errc::bad_value, fmt::format("error: {}: no such file or folder", path.string()));
    if (std::filesystem::is_directory(status)) {
      for (auto& f : toml_files_under(path)) candidates.push_back({std::move(f), false});
    } else {
      candidates.push_back({path, true});
    }
  }
  // A file named and also found in a folder counts once, as named (its errors are the user's).
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
    const auto ka = a.file.lexically_normal(), kb = b.file.lexically_normal();
    return ka != kb ? ka < kb : a.named > b.named;
  });
  candidates.erase(std::unique(candidates.begin(), candidates.end(),
                               [](const Candidate& a, const Candidate& b) {
                                 return a.file.lexically_normal() == b.file.lexically_normal();
                               }),
                   candidates.end());

  std::vector<TestScenario> scenarios;
  for (const Candidate& c : candidates)
    if (auto s = look_at(c, overrides)) scenarios.push_back(std::move(*s));
  if (scenarios.empty())
    throw Error(errc::bad_value, fmt::format("error: no scenario with [[check]] tables in {}", list_of(paths)));

  // The name is the results folder and the golden folder: two scenarios cannot share one.
  std::map<std::string, const TestScenario*> by_name;
  for (const TestScenario& s : scenarios) {
    const auto [it, added] = by_name.emplace(s.name, &s);
    if (!added)
      throw Error(errc::bad_scenario,
                  fmt::format("error: {} and {} are both named '{}': their results would share a folder; give one "
                              "another [simulation] name",
                              it->second->file.string(), s.file.string(), s.name));
  }
  return scenarios;
}

}  // namespace vecusim::cli
