#pragma once
// Images of a converted asset. Images in a buffer view are copied with the buffer (asset_document.h)
// and data: URIs stay in the JSON as they are. An image in a file of its own must still be found
// from the output: its URI is rewritten relative to the output's folder, or, with
// `--copy-images`, the file is copied beside the output (keeping its path below the input's
// folder) and named relative to it.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace fdtess {

struct ImageCopy {
  std::string from, to;  // file paths
};

struct ImagePlan {
  std::vector<std::optional<std::string>> uris;  // per image: its new URI, or nothing to keep it
  std::vector<ImageCopy> copies;                 // files to copy, when copying
};

struct ImageOptions {
  std::string input_dir;    // the input's folder ("" for the current one)
  std::string output_path;  // the output file ("-": standard output, in the current folder)
  bool copy = false;        // --copy-images
  std::string file;         // names the input in messages
};

// Where each image of `document` (the input JSON) goes. Throws InputError naming the image for a
// URI that cannot be decoded, or, when copying, a file that is not there.
ImagePlan plan_images(const nlohmann::ordered_json& document, const ImageOptions& options);

// Copies the files, creating folders as needed. Throws InputError naming the source when it
// cannot be read, OutputError when the copy cannot be written.
void copy_images(const ImagePlan& plan, const std::string& file);

}  // namespace fdtess
