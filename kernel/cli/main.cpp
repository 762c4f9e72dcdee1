// vecusim: the command line.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "commands.hpp"
#include "vecusim/config.hpp"
#include "vecusim/error.hpp"

int main(int argc, char** argv) {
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

  // CLI11 would say only "A subcommand is required" for a word it does not know.
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands({})) names.push_back(sub->get_name());
  if (argc > 1 && argv[1][0] != '-' && std::find(names.begin(), names.end(), argv[1]) == names.end()) {
    const auto near = vecusim::closest_match(argv[1], names);
    fmt::print(stderr, "error: unknown command '{}'{} (vecusim --help lists the commands)\n", argv[1],
               near ? fmt::format("; did you mean '{}'?", *near) : "");
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 uses exceptions for --help and --version too; those exit 0.
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const vecusim::cli::CommandFailed& e) {
    if (*e.what() != '\0') fmt::print(stderr, "{}\n", e.what());
    return e.code;
  } catch (const vecusim::Error& e) {
    fmt::print(stderr, "{}\n", e.what());
    return vecusim::is_input_error(e.code()) ? 2 : 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  }
  return 0;
}
