#pragma once
// One output byte stream, buffered, written with write(2).
//
// A regular file (or a path that does not exist yet) is written to a temporary file beside it
// and renamed over it by commit(); until then the target is untouched, and the temporary is
// removed if the OutputFile is destroyed without a commit (any failure). Standard output ("-")
// and an existing non-regular file (a device such as /dev/null, a FIFO) are written directly;
// nothing is ever created in /dev.
//
// Errors are OutputErrors naming the output. A reader that went away (EPIPE) is an
// OutputClosed, so that the caller can stop quietly. SIGPIPE must be ignored by the caller for
// that to be seen (see ignore_sigpipe()).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "util/error.h"

namespace fdtess {

// The reader of the output closed it (a pipe into `head`, a closed socket).
class OutputClosed : public OutputError {
 public:
  using OutputError::OutputError;
};

// Sets SIGPIPE to be ignored for the process, so that writing to a closed pipe fails with EPIPE
// instead of killing the process.
void ignore_sigpipe();

class OutputFile {
 public:
  // Buffer size: large enough that write(2) calls cost nothing next to evaluation, and small
  // next to the rest of a run's memory, since every run that writes more than this touches all
  // of it (docs/PERFORMANCE.md measured 1 MiB against this).
  static constexpr std::size_t kBufferBytes = std::size_t{1} << 18;
  // A pipe the output goes into is enlarged to this (kernel memory, not the process's), so
  // that a reader that lags by a few buffers does not stall the writer.
  static constexpr std::size_t kPipeBytes = std::size_t{1} << 20;
  // write() hands blocks of at least this many bytes to write(2) without copying them.
  static constexpr std::size_t kDirectBytes = std::size_t{1} << 16;

  // Opens `path` ("-" for standard output). Throws OutputError when it cannot be opened: a
  // directory, a missing directory, no permission, a new file in /dev.
  explicit OutputFile(const std::string& path);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  // The name for messages: the path, or "<stdout>".
  const std::string& name() const { return name_; }
  // The same name for a path not (yet) opened.
  static std::string name_of(const std::string& path) { return path == "-" ? "<stdout>" : path; }
  // True when the output is a temporary regular file, where patch() works.
  bool seekable() const { return !temp_path_.empty(); }
  // Bytes written so far, buffered or not.
  std::uint64_t size() const { return written_ + used_; }

  void write(const void* data, std::size_t bytes);
  void write(std::span<const std::byte> bytes) { write(bytes.data(), bytes.size()); }
  void write(std::string_view text) { write(text.data(), text.size()); }
  // Appends `bytes` (at most kBufferBytes) that the caller writes in place, at the pointer
  // returned, before the next call: data encoded straight into the buffer, without a copy.
  unsigned char* extend(std::size_t bytes);
  // Overwrites bytes at `offset` < size(), which were written before. Seekable outputs only.
  void patch(std::uint64_t offset, const void* data, std::size_t bytes);

  // Writes out the buffer, closes, and for a temporary renames it over the target.
  void commit();

 private:
  void flush();
  void write_all(const char* data, std::size_t bytes);
  [[noreturn]] void fail(const char* what, int error) const;
  void discard() noexcept;

  std::string name_;
  std::string path_;
  std::string temp_path_;  // empty when written directly
  int fd_ = -1;
  bool owns_fd_ = false;
  bool committed_ = false;
  std::uint64_t written_ = 0;
  std::unique_ptr<unsigned char[]> buffer_;  // kBufferBytes, of which used_ hold data
  std::size_t used_ = 0;
};

}  // namespace fdtess
