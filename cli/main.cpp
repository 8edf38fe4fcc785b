// fdtess: parses the command line, runs the chosen subcommand, and turns errors into one line on
// stderr and the exit codes of src/util/error.h.
#include <CLI/CLI.hpp>

#include <iostream>
#include <new>
#include <string>
#include <vector>

#include "allocator.h"
#include "commands.h"
#include "fdtess/version.h"
#include "util/error.h"

namespace {

int fail(fdtess::ExitCode code, std::string message) {
  for (char& c : message)  // one line, whatever the message holds
    if (c == '\n' || c == '\r') c = ' ';
  std::cerr << "fdtess: " << message << "\n";
  return static_cast<int>(code);
}

}  // namespace

int main(int argc, char** argv) {
  fdtess::cli::configure_allocator();
  using fdtess::ExitCode;
  CLI::App app{"Tessellates Catmull-Clark subdivision surfaces by forward differencing.", "fdtess"};
  app.set_version_flag("--version", std::string("fdtess ") + fdtess::kVersion);
  app.require_subcommand(1);

  // One line per subcommand: add_<name>_command() lives in cli/<name>_command.cpp and is
  // declared in commands.h.
  const std::vector<fdtess::cli::Command> commands = {
      fdtess::cli::add_info_command(app),
      fdtess::cli::add_tessellate_command(app),
      fdtess::cli::add_batch_command(app),
      fdtess::cli::add_help_command(app),
  };

  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help, --version
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    if (app.get_subcommands().empty() && argc > 1 && argv[1][0] != '-')
      return fail(ExitCode::kUsageError,
                  std::string("unknown subcommand '") + argv[1] + "' (see fdtess --help)");
    return fail(ExitCode::kUsageError, std::string(e.what()) + " (see fdtess --help)");
  }

  try {
    for (const fdtess::cli::Command& command : commands)
      if (command.app->parsed()) return command.run();
    return fail(ExitCode::kUsageError, "no subcommand (see fdtess --help)");
  } catch (const fdtess::InputError& e) {
    return fail(ExitCode::kInputError, e.what());
  } catch (const fdtess::UsageError& e) {
    return fail(ExitCode::kUsageError, e.what());
  } catch (const fdtess::OutputError& e) {
    return fail(ExitCode::kOutputError, e.what());
  } catch (const std::bad_alloc&) {
    return fail(ExitCode::kInputError, "out of memory");
  } catch (const std::exception& e) {
    return fail(ExitCode::kInputError, std::string("internal error: ") + e.what());
  }
}
