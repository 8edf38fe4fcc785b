#pragma once
// SIGINT and SIGTERM as a request to stop: the running command polls interrupted(), cleans up
// (a writer removes its partial output) and exits with ExitCode::kInterrupted.
#include <iostream>
#include <optional>

#include "out/mesh_writer.h"
#include "out/output_file.h"
#include "progress_bar.h"
#include "util/error.h"

namespace fdtess::cli {

// From here on the first SIGINT or SIGTERM sets interrupted(); a second one ends the process
// at once, as the default action would.
void catch_interrupts();
bool interrupted();

// Runs `write` (a command's writing of its output, reporting to `bar`) with SIGPIPE ignored
// and interrupts caught. Returns the exit code when it stopped early: the reader of the output
// went away (nothing to tell), or an interrupt came (said on stderr); nothing when it finished.
template <class Write>
std::optional<int> run_output_stage(ProgressBar& bar, Write&& write) {
  ignore_sigpipe();
  catch_interrupts();
  try {
    write();
  } catch (const OutputClosed&) {
    return static_cast<int>(ExitCode::kOutputError);
  } catch (const Interrupted&) {
    bar.finish();
    std::cerr << "fdtess: interrupted\n";
    return static_cast<int>(ExitCode::kInterrupted);
  }
  bar.finish();
  return std::nullopt;
}

}  // namespace fdtess::cli
