#include "batch_inputs.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>
#include <set>
#include <system_error>

namespace fdtess::cli {
namespace {

namespace fs = std::filesystem;

bool is_mesh_file(const fs::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".obj" || ext == ".gltf" || ext == ".glb";
}

// The same folder, as far as the file system can tell (both must exist).
bool same_folder(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  return fs::equivalent(a, b, ec);
}

// Files under `folder`, relative to it, sorted; `out_dir` and what is below it are left out.
std::vector<fs::path> mesh_files_under(const fs::path& folder, const fs::path& out_dir) {
  std::vector<fs::path> found;
  std::error_code ec;
  auto it = fs::recursive_directory_iterator(folder, fs::directory_options::skip_permission_denied, ec);
  for (; !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (it->is_directory(ec) && same_folder(it->path(), out_dir)) {
      it.disable_recursion_pending();
      continue;
    }
    if (it->is_regular_file(ec) && is_mesh_file(it->path()))
      found.push_back(it->path().lexically_relative(folder));
  }
  std::sort(found.begin(), found.end());
  return found;
}

std::string output_for(const fs::path& out_dir, fs::path relative, const std::string& extension) {
  relative.replace_extension(extension);
  return (out_dir / relative).string();
}

}  // namespace

std::vector<BatchJob> find_batch_jobs(const std::vector<std::string>& arguments,
                                      const std::string& out_dir, const std::string& extension) {
  std::vector<BatchJob> jobs;
  for (const std::string& argument : arguments) {
    std::error_code ec;
    const fs::file_status status = fs::status(argument, ec);
    if (fs::is_directory(status)) {
      for (const fs::path& relative : mesh_files_under(argument, out_dir))
        jobs.push_back({(fs::path(argument) / relative).string(),
                        output_for(out_dir, relative, extension), ""});
    } else if (fs::exists(status)) {
      jobs.push_back({argument, output_for(out_dir, fs::path(argument).filename(), extension), ""});
    } else {
      jobs.push_back({argument, "", argument + ": cannot open: " +
                                        (ec ? ec.message() : "No such file or directory")});
    }
  }
  // A repeat of the same pair is dropped; of two inputs for one output the first keeps it.
  const auto normal = [](const std::string& p) { return fs::path(p).lexically_normal().string(); };
  std::set<std::pair<std::string, std::string>> seen;
  std::map<std::string, std::string> writer_of;
  std::vector<BatchJob> unique;
  for (BatchJob& job : jobs) {
    if (!seen.emplace(normal(job.input), normal(job.output)).second) continue;
    if (job.error.empty()) {
      const auto [it, fresh] = writer_of.emplace(normal(job.output), job.input);
      if (!fresh)
        job.error = job.input + ": its output " + job.output + " is also the output of " + it->second;
    }
    unique.push_back(std::move(job));
  }
  return unique;
}

}  // namespace fdtess::cli
