#include "io/gltf_file_access.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <string_view>
#include <vector>

namespace fdtess {
namespace {

const GltfFileAccess& access_of(void* user_data) { return *static_cast<const GltfFileAccess*>(user_data); }

// tinygltf joins each folder it searches with the URI: the input's folder first, then ".".
// Only the first is ours to read from; with no folder both are the current one.
bool under_base(const std::string& path, const GltfFileAccess& access) {
  if (access.base_dir.empty()) return true;
  // tinygltf joins with a '/' unless the folder ends in one: "/a/b" must not admit "/a/bc/x".
  const std::string& base = access.base_dir;
  if (!std::string_view(path).starts_with(base)) return false;
  return base.back() == '/' || (path.size() > base.size() && path[base.size()] == '/');
}

bool file_exists(const std::string& path, void* user_data) {
  struct stat st {};
  return under_base(path, access_of(user_data)) && ::stat(path.c_str(), &st) == 0 &&
         S_ISREG(st.st_mode);
}

// No expansion of "~" or variables: a URI names a file, not a shell word.
std::string expand_file_path(const std::string& path, void*) { return path; }

bool read_whole_file(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                     void* user_data) {
  const GltfFileAccess& access = access_of(user_data);
  if (!under_base(path, access)) {
    if (err) *err += "not in the input's folder";
    return false;
  }
  // O_NONBLOCK: opening a FIFO must not wait for a writer; fstat then refuses it.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) {
    if (err) *err += "cannot open it";
    return false;
  }
  struct stat st {};
  bool ok = ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode);
  if (!ok && err) *err += "not a regular file";
  if (ok && std::uint64_t(st.st_size) > access.max_bytes) {
    ok = false;
    if (err) *err += "larger than " + std::to_string(access.max_bytes) + " bytes";
  }
  if (ok) {
    out->resize(std::size_t(st.st_size));
    std::size_t done = 0;
    while (done < out->size()) {
      const ssize_t n = ::read(fd, out->data() + done, out->size() - done);
      if (n > 0) {
        done += std::size_t(n);
      } else if (n == 0 || errno != EINTR) {
        break;  // the file shrank while read, or an I/O error
      }
    }
    ok = done == out->size();
    if (!ok && err) *err += "read failed";
  }
  ::close(fd);
  return ok;
}

}  // namespace

tinygltf::FsCallbacks confined_file_callbacks(GltfFileAccess& access) {
  tinygltf::FsCallbacks callbacks{};
  callbacks.FileExists = &file_exists;
  callbacks.ExpandFilePath = &expand_file_path;
  callbacks.ReadWholeFile = &read_whole_file;
  callbacks.WriteWholeFile = nullptr;  // fdtess never writes through tinygltf
  callbacks.user_data = &access;
  return callbacks;
}

}  // namespace fdtess
