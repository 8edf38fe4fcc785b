#include "util/percent_coding.h"

namespace fdtess {
namespace {

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// The byte of the escape at uri[k] ('%'), or -1 if there is no well-formed one there.
int escaped_byte(std::string_view uri, std::size_t k) {
  if (k + 2 >= uri.size()) return -1;
  const int hi = hex_value(uri[k + 1]), lo = hex_value(uri[k + 2]);
  return hi < 0 || lo < 0 ? -1 : hi * 16 + lo;
}

// RFC 3986's unreserved characters, and '/' when `keep_slashes`, as they are; every other byte
// as "%XY".
std::string percent_encode(std::string_view text, bool keep_slashes) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  std::string s;
  for (const unsigned char c : text) {
    const bool plain = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                       c == '-' || c == '.' || c == '_' || c == '~' || (keep_slashes && c == '/');
    if (plain) {
      s += static_cast<char>(c);
    } else {
      s += '%';
      s += kHex[c >> 4];
      s += kHex[c & 15];
    }
  }
  return s;
}

}  // namespace

std::optional<std::string> percent_decode(std::string_view uri) {
  std::string s;
  for (std::size_t k = 0; k < uri.size(); ++k) {
    if (uri[k] != '%') {
      s += uri[k];
      continue;
    }
    const int byte = escaped_byte(uri, k);
    if (byte < 0) return std::nullopt;
    s += static_cast<char>(byte);
    k += 2;
  }
  return s;
}

std::string percent_decode_leniently(std::string_view uri) {
  std::string s;
  for (std::size_t k = 0; k < uri.size(); ++k) {
    const int byte = uri[k] == '%' ? escaped_byte(uri, k) : -1;
    if (byte < 0) {
      s += uri[k];
      continue;
    }
    s += static_cast<char>(byte);
    k += 2;
  }
  return s;
}

std::string percent_encode_path(std::string_view path) { return percent_encode(path, true); }

std::string percent_encode_segment(std::string_view segment) { return percent_encode(segment, false); }

}  // namespace fdtess
