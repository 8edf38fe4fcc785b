#include "io/gltf_uri_check.h"

#include <nlohmann/json.hpp>

#include <cctype>
#include <filesystem>
#include <optional>

#include "util/error.h"
#include "util/percent_coding.h"

namespace fdtess {
namespace {

namespace fs = std::filesystem;

// "scheme:" as RFC 3986 defines it: a letter, then letters, digits, '+', '-' or '.'.
bool has_scheme(std::string_view uri) {
  const std::size_t colon = uri.find(':');
  if (colon == uri.npos || colon == 0 || !std::isalpha(static_cast<unsigned char>(uri[0]))) return false;
  for (std::size_t i = 1; i < colon; ++i) {
    const char c = uri[i];
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '+' && c != '-' && c != '.') return false;
  }
  return true;
}

// Why `uri` may not be opened, or nothing if it may.
std::optional<std::string> refusal(const std::string& uri, const fs::path& base) {
  if (uri.starts_with("data:")) return std::nullopt;
  if (has_scheme(uri)) return "is not a relative file path";
  const std::string path = percent_decode_leniently(uri);
  if (path.find('\0') != path.npos) return "holds a NUL byte";
  if (fs::path(path).is_absolute() || path.starts_with("\\")) return "is an absolute path";
  std::error_code ec;
  const fs::path root = fs::weakly_canonical(base, ec);
  const fs::path target = fs::weakly_canonical(base / path, ec);
  if (ec) return std::nullopt;  // cannot be resolved: opening it fails with its own message
  const fs::path relative = target.lexically_relative(root);
  if (relative.empty() || *relative.begin() == "..") return "is outside the input's folder";
  return std::nullopt;
}

}  // namespace

void check_gltf_uris(std::string_view json, const std::string& base_dir, const std::string& file) {
  const nlohmann::json doc = nlohmann::json::parse(json, nullptr, false);
  if (doc.is_discarded() || !doc.is_object()) return;
  const fs::path base = base_dir.empty() ? fs::path(".") : fs::path(base_dir);
  for (const char* kind : {"buffers", "images"}) {
    const auto list = doc.find(kind);
    if (list == doc.end() || !list->is_array()) continue;
    for (std::size_t i = 0; i < list->size(); ++i) {
      const nlohmann::json& entry = (*list)[i];
      if (!entry.is_object() || !entry.contains("uri") || !entry["uri"].is_string()) continue;
      const std::string uri = entry["uri"].get<std::string>();
      if (const auto why = refusal(uri, base)) {
        const std::string place = std::string(kind).substr(0, std::string(kind).size() - 1) + " " +
                                  std::to_string(i);
        throw InputError(file, place,
                         "URI '" + uri + "' " + *why +
                             "; refusing to read it (--allow-external-paths allows it)");
      }
    }
  }
}

std::optional<std::string> with_absolute_paths_relative(std::string_view json,
                                                        const std::string& base_dir) {
  nlohmann::json doc = nlohmann::json::parse(json, nullptr, false);
  if (doc.is_discarded() || !doc.is_object()) return std::nullopt;
  std::error_code ec;
  const fs::path base = fs::absolute(base_dir.empty() ? fs::path(".") : fs::path(base_dir), ec);
  bool edited = false;
  for (const char* kind : {"buffers", "images"}) {
    const auto list = doc.find(kind);
    if (list == doc.end() || !list->is_array()) continue;
    for (nlohmann::json& entry : *list) {
      if (!entry.is_object() || !entry.contains("uri") || !entry["uri"].is_string()) continue;
      const fs::path path = percent_decode_leniently(entry["uri"].get<std::string>());
      if (!path.is_absolute()) continue;
      entry["uri"] = path.lexically_relative(base).generic_string();
      edited = true;
    }
  }
  if (!edited) return std::nullopt;
  return doc.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace fdtess
