#pragma once
// RFC 3986 percent-encoding, for the URIs of glTF files: the images a conversion copies and
// the buffers and images a reader may open.
#include <optional>
#include <string>
#include <string_view>

namespace fdtess {

// `uri` with each escape "%XY" (two hex digits) replaced by its byte; nothing when an escape
// is malformed (a '%' without two hex digits after it).
std::optional<std::string> percent_decode(std::string_view uri);

// The same, but a malformed escape is kept as it is: what tinygltf does before it opens a
// file, so a check of the path it will open must decode the same way.
std::string percent_decode_leniently(std::string_view uri);

// A relative path as a URI: the unreserved characters and '/' as they are, every other byte
// escaped, with upper-case hex digits.
std::string percent_encode_path(std::string_view path);
// The same for one segment of a path, such as a file name: '/' is escaped too.
std::string percent_encode_segment(std::string_view segment);

}  // namespace fdtess
