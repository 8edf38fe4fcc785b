#pragma once
// `fdtess batch INPUT... --out-dir DIR`: tessellates many inputs, N at once.
//
// Each input runs as a child process, `fdtess tessellate INPUT -o OUTPUT` with the shared
// options as given, single-threaded. A process of its own is what keeps one input from stopping
// the others whatever happens to it: an exception is already contained by a thread, but a crash,
// an abort or the kernel's out-of-memory killer ends a whole process, and a leak or a stuck
// allocation would stay with the batch. The parent only schedules, relays each child's messages
// whole lines at a time, draws one bar over the inputs and counts.
#include <string>
#include <vector>

#include "tessellate_command.h"

namespace fdtess::cli {

struct BatchOptions {
  std::vector<std::string> inputs;  // files and folders
  std::string out_dir;
  int jobs = 1;                     // children at once
  bool skip_existing = false;       // an output that exists counts as skipped
  // format, stats and quiet as tessellate takes them; verbose and progress for the batch.
  TessellateOptions tessellate;
  // The shared tessellate options as given, for every child (tessellate_options.h).
  std::vector<std::string> child_arguments;
};

// Runs the batch. Prints one error line per failed input and a summary on stderr, and with
// --stats one JSON object per input on stdout. Returns kOk, kInputError when any input failed
// (or none was found), kInterrupted; throws OutputError when the output folder cannot be made.
int run_batch(const BatchOptions& options);

}  // namespace fdtess::cli
