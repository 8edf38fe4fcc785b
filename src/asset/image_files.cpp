#include "asset/image_files.h"

#include <unistd.h>

#include <filesystem>
#include <system_error>

#include "util/error.h"
#include "util/percent_coding.h"

namespace fdtess {
namespace {

namespace fs = std::filesystem;

bool leaves_its_folder(const fs::path& relative) {
  for (const fs::path& part : relative)
    if (part == "..") return true;
  return relative.is_absolute();
}

fs::path folder_of(const std::string& path) {
  const fs::path dir = path == "-" ? fs::path() : fs::path(path).parent_path();
  return fs::absolute(dir.empty() ? fs::path(".") : dir).lexically_normal();
}

}  // namespace

ImagePlan plan_images(const nlohmann::ordered_json& document, const ImageOptions& options) {
  ImagePlan plan;
  const auto images = document.find("images");
  if (images == document.end() || !images->is_array()) return plan;
  const fs::path input_dir = folder_of(options.input_dir.empty() ? "x" : options.input_dir + "/x");
  const fs::path output_dir = folder_of(options.output_path);
  for (std::size_t i = 0; i < images->size(); ++i) {
    const nlohmann::ordered_json& image = (*images)[i];
    plan.uris.emplace_back();
    if (!image.contains("uri") || !image["uri"].is_string()) continue;
    const std::string uri = image["uri"].get<std::string>();
    if (uri.rfind("data:", 0) == 0) continue;
    const std::optional<std::string> decoded = percent_decode(uri);
    if (!decoded) throw InputError(options.file, "image " + std::to_string(i), "URI '" + uri + "' is not a valid URI");
    const fs::path named(*decoded);
    const fs::path source = (named.is_absolute() ? named : input_dir / named).lexically_normal();
    fs::path target = source;
    if (options.copy) {
      target = output_dir / (leaves_its_folder(named) ? named.filename() : named);
      std::error_code ec;
      if (!fs::is_regular_file(source, ec))  // found before any work, not after it
        throw InputError(options.file, "image " + std::to_string(i),
                         "'" + *decoded + "' cannot be copied: it is not a readable file");
      if (target.lexically_normal() != source) plan.copies.push_back({source.string(), target.string()});
    }
    plan.uris.back() = percent_encode_path(target.lexically_relative(output_dir).generic_string());
  }
  return plan;
}

void copy_images(const ImagePlan& plan, const std::string& file) {
  for (const ImageCopy& c : plan.copies) {
    std::error_code ec;
    if (!fs::is_regular_file(c.from, ec))
      throw InputError(file, "", "image file '" + c.from + "' cannot be copied: not a readable file");
    fs::create_directories(fs::path(c.to).parent_path(), ec);
    // Under a temporary name, then renamed: batch runs that share an image folder may copy the
    // same file at once, and a reader must never see half of it.
    const std::string temp = c.to + ".fdtess-" + std::to_string(::getpid());
    if (!fs::copy_file(c.from, temp, fs::copy_options::overwrite_existing, ec) || ec) {
      std::error_code ignored;
      fs::remove(temp, ignored);
      throw OutputError(c.to + ": cannot copy the image: " + (ec ? ec.message() : "unknown error"));
    }
    fs::rename(temp, c.to, ec);
    if (ec) {
      std::error_code ignored;
      fs::remove(temp, ignored);
      throw OutputError(c.to + ": cannot copy the image: " + ec.message());
    }
  }
}

}  // namespace fdtess
