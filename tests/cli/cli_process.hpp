// Runs the vecusim executable as a user would and captures what it prints.
#pragma once

#include <spawn.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../support/process_dirs.hpp"

extern char** environ;

namespace vecusim::test {

struct ProcessResult {
  int exit_code = -1;
  std::string out;  // stdout and stderr together
};

inline ProcessResult run_command(const std::string& command) {
  ProcessResult r;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buffer{};
  std::size_t n;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) r.out.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

inline std::string vecusim_exe() { return std::string(VECUSIM_BINARY_DIR) + "/bin/vecusim"; }

inline ProcessResult vecusim(const std::string& args) { return run_command(vecusim_exe() + " " + args); }

inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::filesystem::path fresh_dir(const std::string& name) { return fresh_test_dir("vecusim-test", name); }

/// Starts vecusim with `args` (no shell, output to this process's) and returns its
/// process id, or -1; for tests that send it signals.
inline pid_t spawn_vecusim(std::vector<std::string> args) {
  std::string exe = vecusim_exe();
  std::vector<char*> argv{exe.data()};
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  return posix_spawn(&pid, exe.c_str(), nullptr, nullptr, argv.data(), environ) == 0 ? pid : -1;
}

/// Its exit status, or 1000 + the signal that ended it.
inline int wait_for(pid_t pid) {
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1000 + WTERMSIG(status);
}

}  // namespace vecusim::test
