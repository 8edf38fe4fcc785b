#pragma once
// SIGINT and SIGTERM as a request to stop: the running command polls interrupted(), cleans up
// (a writer removes its partial output) and exits with ExitCode::kInterrupted.

namespace fdtess::cli {

// From here on the first SIGINT or SIGTERM sets interrupted(); a second one ends the process
// at once, as the default action would.
void catch_interrupts();
bool interrupted();

}  // namespace fdtess::cli
