#pragma once
// The subcommands of `fdtess`. Each lives in its own cli/<name>_command.cpp, adds itself to the
// top-level app with add_<name>_command() and is listed in main.cpp.
#include <CLI/CLI.hpp>

#include <functional>

namespace fdtess::cli {

// A subcommand: its CLI11 app, whose options are bound to storage that `run` owns, and what to
// do when the user chose it. run() returns the exit code, or throws InputError, UsageError or
// OutputError (src/util/error.h), which main() turns into one line on stderr and the exit code.
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

// `fdtess info INPUT [--json] [-d N] [--boundary MODE] [--input-format FORMAT]`.
Command add_info_command(CLI::App& parent);
// `fdtess tessellate INPUT -o OUTPUT [-d N] [--format F] ...` (tessellate_command.h).
Command add_tessellate_command(CLI::App& parent);
// `fdtess batch INPUT... --out-dir DIR [-j N] [tessellate options]` (batch_command.h).
Command add_batch_command(CLI::App& parent);
// `fdtess help [SUBCOMMAND]`: that subcommand's --help, or the top-level help.
Command add_help_command(CLI::App& parent);

}  // namespace fdtess::cli
