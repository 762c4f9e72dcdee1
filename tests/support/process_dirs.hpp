// Folders for the files of a test. Each test process works in folders of its own under the
// system's temporary folder, named with its process id, and removes them when it exits:
// CTest runs every test in a process of its own, and a run leaves nothing behind. Set
// VECUSIM_KEEP_TEST_FILES to keep them for a look after the run.
#pragma once

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace vecusim::test {

namespace detail {

// The per-process folders handed out so far; removed when the process exits normally.
class ProcessDirs {
 public:
  static ProcessDirs& instance() {
    static ProcessDirs dirs;
    return dirs;
  }
  std::filesystem::path root(const std::string& prefix) {
    auto dir = std::filesystem::temp_directory_path() / (prefix + "-" + std::to_string(::getpid()));
    for (const auto& d : roots_)
      if (d == dir) return dir;
    roots_.push_back(dir);
    return dir;
  }
  ~ProcessDirs() {
    if (std::getenv("VECUSIM_KEEP_TEST_FILES") != nullptr) return;
    std::error_code ec;
    for (const auto& d : roots_) std::filesystem::remove_all(d, ec);
  }

 private:
  ProcessDirs() = default;
  std::vector<std::filesystem::path> roots_;
};

}  // namespace detail

/// An empty folder `<temp>/<prefix>-<pid>/<name>` (emptied if a test of this process used
/// it before); `<prefix>-<pid>` goes when the process exits.
inline std::filesystem::path fresh_test_dir(const std::string& prefix, const std::string& name) {
  auto dir = detail::ProcessDirs::instance().root(prefix) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace vecusim::test
