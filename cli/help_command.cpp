// `fdtess help [SUBCOMMAND]`: the help of a subcommand, as `fdtess SUBCOMMAND --help` prints it,
// or the top-level help.
#include <iostream>
#include <memory>

#include "commands.h"
#include "util/error.h"

namespace fdtess::cli {

Command add_help_command(CLI::App& parent) {
  auto name = std::make_shared<std::string>();
  CLI::App* app = parent.add_subcommand("help", "Print the help of a subcommand, or this help");
  app->add_option("SUBCOMMAND", *name, "The subcommand to describe");
  CLI::App* top = &parent;
  return {app, [top, name] {
            if (name->empty()) {
              // Not top->help(), which describes the subcommand chosen: this one.
              std::cout << top->get_formatter()->make_help(top, top->get_name(),
                                                           CLI::AppFormatMode::Normal);
            } else {
              CLI::App* sub = nullptr;
              try {
                sub = top->get_subcommand(*name);
              } catch (const CLI::OptionNotFound&) {
                throw UsageError("no subcommand '" + *name + "' (see fdtess --help)");
              }
              std::cout << sub->help(top->get_name());
            }
            std::cout.flush();
            if (!std::cout) throw OutputError("cannot write to standard output");
            return static_cast<int>(ExitCode::kOk);
          }};
}

}  // namespace fdtess::cli
