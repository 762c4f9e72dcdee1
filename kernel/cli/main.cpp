// vecusim: the command line.
#include <cstdio>
#include <iostream>

#include <fmt/format.h>

#include "commands.hpp"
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
