// vecusim: the command line.
#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <system_error>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "commands.hpp"
#include "interrupt.hpp"
#include "vecusim/config.hpp"
#include "vecusim/error.hpp"

namespace {

// A message on stderr; if even stderr cannot be written, the exit status is all that is left.
void print_error(const std::string& message) noexcept {
  std::fputs(message.c_str(), stderr);
  std::fputc('\n', stderr);
}

}  // namespace

int main(int argc, char** argv) {
  vecusim::cli::ignore_broken_pipes();
  CLI::App app{"vecusim: deterministic software-in-the-loop simulation of vECUs on virtual CAN buses", "vecusim"};
  app.set_version_flag("--version", "vecusim " VECUSIM_VERSION);
  app.require_subcommand(1);
  vecusim::cli::add_run_commands(app);
  vecusim::cli::add_can_commands(app);
  vecusim::cli::add_dbc_commands(app);
  vecusim::cli::add_trace_commands(app);
  vecusim::cli::add_signals_commands(app);
  vecusim::cli::add_compare_commands(app);
  vecusim::cli::add_attribute_commands(app);
  vecusim::cli::add_fmu_commands(app);
  vecusim::cli::add_test_commands(app);

  // CLI11 would say only "A subcommand is required" for a word it does not know.
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands({})) names.push_back(sub->get_name());
  if (argc > 1 && argv[1][0] != '-' && std::find(names.begin(), names.end(), argv[1]) == names.end()) {
    const auto near = vecusim::closest_match(argv[1], names);
    print_error(fmt::format("error: unknown command '{}'{} (vecusim --help lists the commands)", argv[1],
                            near ? fmt::format("; did you mean '{}'?", *near) : ""));
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 uses exceptions for --help and --version too; those exit 0.
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const vecusim::cli::CommandFailed& e) {
    if (*e.what() != '\0') print_error(e.what());
    return e.code;
  } catch (const vecusim::Error& e) {
    print_error(e.what());
    return vecusim::is_input_error(e.code()) ? 2 : 1;
  } catch (const std::system_error& e) {
    // Output into a pipe that was closed (`vecusim trace show X | head`): stop quietly, with
    // the status a shell shows for a program that SIGPIPE ended.
    if (e.code().value() == EPIPE) return 128 + SIGPIPE;
    print_error(fmt::format("error: {}", e.what()));
    return 1;
  } catch (const std::exception& e) {
    print_error(fmt::format("error: {}", e.what()));
    return 1;
  }
  if (std::fflush(stdout) != 0 && errno != EPIPE) {
    print_error(fmt::format("error: cannot write to standard output: {}", std::strerror(errno)));
    return 1;
  }
  return 0;
}
