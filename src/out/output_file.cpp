#include "out/output_file.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

namespace fdtess {
namespace {

// True when `dir` is /dev or lies under it, where no file is ever created or renamed: a typo
// there (-o /dev/sdb1x) must not leave a file among the device nodes. /dev/shm is the exception:
// it is an ordinary memory-backed folder that users pick for scratch output.
bool in_dev(const std::filesystem::path& dir) {
  std::error_code ec;
  const std::filesystem::path canonical = std::filesystem::weakly_canonical(dir, ec);
  const std::string s = (ec ? dir : canonical).generic_string();
  if (s == "/dev/shm" || s.rfind("/dev/shm/", 0) == 0) return false;
  return s == "/dev" || s.rfind("/dev/", 0) == 0;
}

mode_t new_file_mode() {
  const mode_t mask = ::umask(0);
  ::umask(mask);
  return 0666 & ~mask;
}

// A pipe holds 64 KiB by default, so each of the writer's 1 MiB writes would block and wake the
// reader sixteen times. Asks for a pipe as large as the buffer (Linux allows an unprivileged
// process up to /proc/sys/fs/pipe-max-size, 1 MiB by default); anything else, or a refusal,
// leaves the output as it is.
void enlarge_pipe(int fd, std::size_t bytes) {
#ifdef F_SETPIPE_SZ
  struct stat st {};
  if (::fstat(fd, &st) == 0 && S_ISFIFO(st.st_mode)) (void)::fcntl(fd, F_SETPIPE_SZ, static_cast<int>(bytes));
#else
  (void)fd;
  (void)bytes;
#endif
}

}  // namespace

void ignore_sigpipe() { ::signal(SIGPIPE, SIG_IGN); }

OutputFile::OutputFile(const std::string& path) : path_(path) {
  buffer_ = std::make_unique_for_overwrite<unsigned char[]>(kBufferBytes);
  if (path == "-") {
    name_ = "<stdout>";
    fd_ = STDOUT_FILENO;
    enlarge_pipe(fd_, kPipeBytes);
    return;
  }
  name_ = path;
  struct stat st {};
  const bool exists = ::stat(path.c_str(), &st) == 0;
  if (!exists && errno != ENOENT) fail("cannot open", errno);
  if (exists && S_ISDIR(st.st_mode)) fail("cannot open", EISDIR);

  std::filesystem::path dir = std::filesystem::path(path).parent_path();
  if (dir.empty()) dir = ".";
  const bool dev = in_dev(dir);
  if ((exists && !S_ISREG(st.st_mode)) || (exists && dev)) {
    // A device, a FIFO, a socket, or a file in /dev: written in place.
    fd_ = ::open(path.c_str(), O_WRONLY | O_CLOEXEC | (S_ISREG(st.st_mode) ? O_TRUNC : 0));
    if (fd_ < 0) fail("cannot open", errno);
    owns_fd_ = true;
    enlarge_pipe(fd_, kPipeBytes);
    return;
  }
  if (dev) throw OutputError(name_ + ": will not create a file in /dev");

  std::string pattern = path + ".tmp.XXXXXX";
  fd_ = ::mkostemp(pattern.data(), O_CLOEXEC);
  if (fd_ < 0) fail("cannot create a temporary file beside it", errno);
  owns_fd_ = true;
  temp_path_ = pattern;
  const mode_t mode = exists ? (st.st_mode & 07777) : new_file_mode();
  if (::fchmod(fd_, mode) != 0) {
    const int error = errno;
    discard();
    fail("cannot set permissions", error);
  }
}

OutputFile::~OutputFile() {
  if (!committed_) discard();
}

void OutputFile::discard() noexcept {
  if (owns_fd_ && fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (!temp_path_.empty()) ::unlink(temp_path_.c_str());
  temp_path_.clear();
}

void OutputFile::fail(const char* what, int error) const {
  const std::string message = name_ + ": " + what + ": " + std::strerror(error);
  if (error == EPIPE) throw OutputClosed(message);
  throw OutputError(message);
}

void OutputFile::write(const void* data, std::size_t bytes) {
  const char* p = static_cast<const char*>(data);
  // A block this large goes out as it is, after what is buffered: copying it into the buffer
  // would only add a pass over its bytes (on the thread that writes, in the parallel passes).
  if (bytes >= kDirectBytes) {
    flush();
    write_all(p, bytes);
    return;
  }
  if (used_ + bytes > kBufferBytes) flush();
  std::memcpy(buffer_.get() + used_, p, bytes);
  used_ += bytes;
}

unsigned char* OutputFile::extend(std::size_t bytes) {
  if (bytes > kBufferBytes) throw std::logic_error("OutputFile::extend past the buffer");
  if (used_ + bytes > kBufferBytes) flush();
  unsigned char* p = buffer_.get() + used_;
  used_ += bytes;
  return p;
}

void OutputFile::flush() {
  if (used_ == 0) return;
  write_all(reinterpret_cast<const char*>(buffer_.get()), used_);
  used_ = 0;
}

void OutputFile::write_all(const char* data, std::size_t bytes) {
  while (bytes > 0) {
    const ssize_t n = ::write(fd_, data, bytes);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("cannot write", errno);
    }
    data += n;
    bytes -= static_cast<std::size_t>(n);
    written_ += static_cast<std::uint64_t>(n);
  }
}

void OutputFile::patch(std::uint64_t offset, const void* data, std::size_t bytes) {
  if (!seekable()) throw std::logic_error("patch() on an output that is not seekable");
  flush();
  const char* p = static_cast<const char*>(data);
  while (bytes > 0) {
    const ssize_t n = ::pwrite(fd_, p, bytes, static_cast<off_t>(offset));
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("cannot write", errno);
    }
    p += n;
    bytes -= static_cast<std::size_t>(n);
    offset += static_cast<std::uint64_t>(n);
  }
}

void OutputFile::commit() {
  flush();
  if (owns_fd_) {
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0) fail("cannot write", errno);
  }
  if (!temp_path_.empty()) {
    if (::rename(temp_path_.c_str(), path_.c_str()) != 0) fail("cannot rename the temporary file", errno);
    temp_path_.clear();
  }
  committed_ = true;
}

}  // namespace fdtess
