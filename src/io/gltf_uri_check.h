#pragma once
// Which files a glTF may make the reader open. A .gltf names its buffers and images by URI, and
// a file from an asset library or a download must not be able to read /etc/passwd or
// ../../secrets into the output: only data: URIs and relative paths that stay inside the
// input's folder (after resolving "..", symbolic links and percent-escapes) are allowed, unless
// the user allows external paths.
#include <optional>
#include <string>
#include <string_view>

namespace fdtess {

// Checks every buffers[i].uri and images[i].uri of the glTF JSON `json`. `base_dir` is the
// input's folder ("" for the current directory), `file` names the input in messages. Throws
// InputError "FILE:buffer 2: URI '...' is outside the input's folder ..." for the first URI
// that is absolute, has a scheme other than data:, or resolves outside `base_dir`. JSON that
// does not parse is left for the glTF parser to reject.
void check_gltf_uris(std::string_view json, const std::string& base_dir, const std::string& file);

// For when external paths are allowed: the glTF loader prepends the base folder to every URI,
// so an absolute path must become one relative to `base_dir`. Returns the JSON with every
// absolute buffer and image path rewritten, or nothing when there is none.
std::optional<std::string> with_absolute_paths_relative(std::string_view json,
                                                        const std::string& base_dir);

}  // namespace fdtess
