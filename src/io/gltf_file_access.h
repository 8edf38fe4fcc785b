#pragma once
// The file system as tinygltf sees it while it loads one input. Its own callbacks would read
// whatever a buffer URI names: a folder (whose "size" is 2^63, which it then allocates), a
// FIFO (which blocks), a device; and a URI not found beside the input is looked up again in
// the working directory, so a downloaded .gltf could read the user's files from wherever
// fdtess happens to run. These callbacks open only regular files, only below the input's own
// folder, and no larger than a glTF input may be. (gltf_uri_check.h has already refused URIs
// that leave the folder, unless the user allowed them; this is the other half.)
#include <cstdint>
#include <string>

#include "io/tinygltf_config.h"

namespace fdtess {

struct GltfFileAccess {
  std::string base_dir;     // the input's folder as tinygltf is given it; "" = current folder
  std::uint64_t max_bytes;  // the most one file may hold
};

// Callbacks for TinyGLTF::SetFsCallbacks. `access` is their user data: it must outlive the
// loader. A refused file reads as "not found" or as a read error naming why.
tinygltf::FsCallbacks confined_file_callbacks(GltfFileAccess& access);

}  // namespace fdtess
