#pragma once
// Which files `fdtess batch` converts, and where each output goes.
//
// A file argument is taken whatever its name; a folder argument is searched recursively for
// .obj, .gltf and .glb files (any case), skipping the output folder when it lies inside. Each
// output is OUT_DIR / (the input's path relative to the folder argument it was found under,
// or its file name for a file argument) with the extension of the output format.
#include <string>
#include <vector>

namespace fdtess::cli {

struct BatchJob {
  std::string input;
  std::string output;
  // Set when the job cannot run: a missing argument, or an output another job writes. The job
  // then counts as failed, and the message is its error line.
  std::string error;
};

// The jobs, in argument order, each folder's files sorted by relative path. An input named by
// two arguments (same input, same output) is listed once.
std::vector<BatchJob> find_batch_jobs(const std::vector<std::string>& arguments,
                                      const std::string& out_dir, const std::string& extension);

}  // namespace fdtess::cli
