// The `vecusim` command line: each group of subcommands is added by its own file.
//
// A command's callback does its work and returns normally for exit code 0, or throws:
// vecusim::Error with an input error code (bad_value, bad_scenario, bad_input_file,
// plugin_load) exits with 2, any other vecusim::Error with 1, and CommandFailed with the
// code it carries (after printing its message, if any, to stderr).
#pragma once

#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

namespace vecusim::cli {

struct CommandFailed : std::runtime_error {
  CommandFailed(int exit_code, const std::string& message) : std::runtime_error(message), code(exit_code) {}
  int code;
};

void add_run_commands(CLI::App& app);        // run, check
void add_can_commands(CLI::App& app);        // can timing, can rta
void add_dbc_commands(CLI::App& app);        // dbc show / decode / encode
void add_trace_commands(CLI::App& app);      // trace decode / convert
void add_signals_commands(CLI::App& app);    // signals show / convert
void add_compare_commands(CLI::App& app);    // compare
void add_attribute_commands(CLI::App& app);  // attribute
void add_fmu_commands(CLI::App& app);        // fmu export / info
void add_test_commands(CLI::App& app);       // test

}  // namespace vecusim::cli
