#pragma once
// Reading any supported input: picks the reader (OBJ, glTF, GLB) for a path or standard input.
#include <optional>
#include <string>

#include "io/polygon_soup.h"

namespace fdtess {

enum class InputFormat { kObj, kGltf, kGlb };

// "obj", "gltf" or "glb" in any case, as --input-format takes them; throws UsageError otherwise.
InputFormat parse_input_format(const std::string& name);

// Reads `path`, or standard input for "-". The format is `forced` if given, else the path's
// extension (.obj, .gltf, .glb in any case), else sniffed from the first bytes: "glTF" is GLB,
// '{' after blanks is glTF JSON, anything else OBJ. OBJ is streamed; glTF from standard input
// is read into memory, and its relative buffer URIs are found in the current directory.
// Throws InputError: "cannot open: <reason>" for a file that cannot be read, or the reader's
// error for malformed input.
PolygonSoup read_input(const std::string& path, std::optional<InputFormat> forced);

struct ReadOptions {
  std::optional<InputFormat> format;  // as `forced` above
  bool allow_external_paths = false;  // glTF URIs outside the input's folder (GltfSource)
};

// The format `path` would be read as: `forced`, else its extension, else sniffed from its first
// bytes. Nothing for standard input without `forced` (sniffing would consume it). Throws
// InputError when a file to sniff cannot be opened.
std::optional<InputFormat> input_format_of(const std::string& path, std::optional<InputFormat> forced);

// As above, with every reading option.
PolygonSoup read_input(const std::string& path, const ReadOptions& options);

}  // namespace fdtess
