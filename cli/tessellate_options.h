#pragma once
// The options `tessellate` and `batch` share: how to read, tessellate and write one input. One
// function adds them to either subcommand, so the two cannot drift apart, and batch hands them
// to each of its `fdtess tessellate` runs as the user typed them (given_arguments()).
#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "progress_bar.h"
#include "tessellate_command.h"

namespace fdtess::cli {

// What the command line sets, before it is checked against the input.
struct TessellateFlags {
  TessellateOptions options;  // input, output and threads are the subcommand's own
  std::string boundary;       // "", "edge-only" or "edge-and-corner"
  std::string crease_method;  // "", "uniform" or "chaikin"
  std::string uv;             // a name of uv_mode.h, "boundaries" unless given
};

// Adds -d, --format, --triangles, --boundary, --crease-method, --uv, --input-format, --allow-external-paths,
// --max-output-bytes, --stats, -q and the Draco options (draco_options.h) to `app`, bound to `flags`, in an option group. Returns
// the group: options added to it later are shared by both subcommands and passed on by batch.
CLI::App& add_tessellate_options(CLI::App& app, TessellateFlags& flags);

// flags.options with the boundary rule, the crease method and the UV mode parsed.
TessellateOptions resolve(const TessellateFlags& flags);

// The options of `group` given on the command line, as arguments for `fdtess tessellate`:
// "--name=value" for each value, "--name" for each use of a flag.
std::vector<std::string> given_arguments(const CLI::App& group);

// -v/--verbose, --progress and --no-progress, which every long-running subcommand takes.
void add_report_options(CLI::App& app, bool& verbose, ProgressMode& progress);

}  // namespace fdtess::cli
