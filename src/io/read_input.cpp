#include "io/read_input.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <streambuf>
#include <string_view>
#include <utility>

#include "io/gltf_reader.h"
#include "io/obj_reader.h"
#include "util/error.h"

namespace fdtess {
namespace {

// Bytes looked at to tell the formats apart: a JSON file's '{' comes after at most this much
// leading whitespace.
constexpr std::size_t kSniffBytes = 4096;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::optional<InputFormat> format_from_extension(const std::string& path) {
  const std::string ext = lower(std::filesystem::path(path).extension().string());
  if (ext == ".obj") return InputFormat::kObj;
  if (ext == ".gltf") return InputFormat::kGltf;
  if (ext == ".glb") return InputFormat::kGlb;
  return std::nullopt;
}

InputFormat sniff(std::string_view head) {
  if (head.starts_with("glTF")) return InputFormat::kGlb;
  if (head.starts_with("\xEF\xBB\xBF")) head.remove_prefix(3);  // UTF-8 byte order mark
  const std::size_t first = head.find_first_not_of(" \t\r\n");
  if (first != head.npos && head[first] == '{') return InputFormat::kGltf;
  return InputFormat::kObj;
}

std::string read_head(std::streambuf& in, const std::string& name) {
  std::string head(kSniffBytes, '\0');
  std::streamsize got = 0;
  try {
    got = in.sgetn(head.data(), static_cast<std::streamsize>(head.size()));
  } catch (const std::exception& e) {  // a file stream buffer throws on a read error
    throw InputError(name == "-" ? "" : name, "", std::string("read error: ") + e.what());
  }
  head.resize(got > 0 ? static_cast<std::size_t>(got) : 0);
  return head;
}

// Serves the bytes already read for sniffing, then the rest of the underlying stream, so
// that a reader sees the input from its first byte (and OBJ line numbers stay right).
class PrefixedStreambuf : public std::streambuf {
 public:
  PrefixedStreambuf(std::string head, std::streambuf& rest)
      : head_(std::move(head)), rest_(rest) {
    setg(head_.data(), head_.data(), head_.data() + head_.size());
  }

 protected:
  int_type underflow() override {
    if (gptr() < egptr()) return traits_type::to_int_type(*gptr());
    const std::streamsize got = rest_.sgetn(buf_.data(), static_cast<std::streamsize>(buf_.size()));
    if (got <= 0) return traits_type::eof();
    setg(buf_.data(), buf_.data(), buf_.data() + got);
    return traits_type::to_int_type(*gptr());
  }

 private:
  std::string head_;
  std::streambuf& rest_;
  std::array<char, 1 << 16> buf_{};
};

PolygonSoup read_stream(std::istream& in, InputFormat format, const std::string& name,
                        bool allow_external_paths) {
  if (format == InputFormat::kObj) return read_obj(in, name, ObjOptions{allow_external_paths});
  const GltfContainer container =
      format == InputFormat::kGlb ? GltfContainer::kBinary : GltfContainer::kJson;
  return read_gltf(in, GltfSource{name, "", container, allow_external_paths});
}

PolygonSoup read_stdin(std::optional<InputFormat> forced, bool allow_external_paths) {
  if (forced) return read_stream(std::cin, *forced, "-", allow_external_paths);
  std::streambuf& in = *std::cin.rdbuf();
  std::string head = read_head(in, "-");
  const InputFormat format = sniff(head);
  PrefixedStreambuf buf(std::move(head), in);
  std::istream stream(&buf);
  return read_stream(stream, format, "-", allow_external_paths);
}

InputFormat sniff_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError(path, "", std::string("cannot open: ") + std::strerror(EISDIR));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", std::string("cannot open: ") + std::strerror(errno));
  return sniff(read_head(*in.rdbuf(), path));
}

}  // namespace

InputFormat parse_input_format(const std::string& name) {
  const std::string key = lower(name);
  if (key == "obj") return InputFormat::kObj;
  if (key == "gltf") return InputFormat::kGltf;
  if (key == "glb") return InputFormat::kGlb;
  throw UsageError("unknown input format '" + name + "': expected obj, gltf or glb");
}

std::optional<InputFormat> input_format_of(const std::string& path, std::optional<InputFormat> forced) {
  if (forced) return forced;
  if (path == "-") return std::nullopt;
  if (const auto format = format_from_extension(path)) return format;
  return sniff_file(path);
}

PolygonSoup read_input(const std::string& path, std::optional<InputFormat> forced) {
  return read_input(path, ReadOptions{forced, false});
}

PolygonSoup read_input(const std::string& path, const ReadOptions& options) {
  const bool external = options.allow_external_paths;
  if (path == "-") return read_stdin(options.format, external);
  std::optional<InputFormat> format = options.format ? options.format : format_from_extension(path);
  if (!format) format = sniff_file(path);
  switch (*format) {
    case InputFormat::kObj: return read_obj_file(path, ObjOptions{external});
    case InputFormat::kGltf: return read_gltf_file(path, GltfContainer::kJson, external);
    case InputFormat::kGlb: return read_gltf_file(path, GltfContainer::kBinary, external);
  }
  return read_obj_file(path, ObjOptions{external});
}

}  // namespace fdtess
