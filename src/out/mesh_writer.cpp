#include "out/mesh_writer.h"

#include <cctype>
#include <filesystem>

#include "out/gltf_writer.h"
#include "out/obj_writer.h"
#include "out/ply_writer.h"
#include "util/error.h"

namespace fdtess {
namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::optional<OutputFormat> format_named(const std::string& name) {
  const std::string s = lower(name);
  if (s == "glb") return OutputFormat::kGlb;
  if (s == "gltf") return OutputFormat::kGltf;
  if (s == "obj") return OutputFormat::kObj;
  if (s == "ply") return OutputFormat::kPly;
  return std::nullopt;
}

}  // namespace

OutputFormat parse_output_format(const std::string& name) {
  if (const auto f = format_named(name)) return *f;
  throw UsageError("unknown output format '" + name + "' (glb, gltf, obj or ply)");
}

std::optional<OutputFormat> output_format_from_path(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext.size() < 2) return std::nullopt;
  return format_named(ext.substr(1));
}

const char* output_format_name(OutputFormat format) {
  switch (format) {
    case OutputFormat::kGlb: return "glb";
    case OutputFormat::kGltf: return "gltf";
    case OutputFormat::kObj: return "obj";
    case OutputFormat::kPly: return "ply";
  }
  return "?";
}

WriteResult write_tessellation(const Tessellator& tessellator, const WriteOptions& options) {
  switch (options.format) {
    case OutputFormat::kGlb: return write_glb(tessellator, options);
    case OutputFormat::kGltf: return write_gltf(tessellator, options);
    case OutputFormat::kObj: return write_obj(tessellator, options);
    case OutputFormat::kPly: return write_ply(tessellator, options);
  }
  throw std::logic_error("unknown output format");
}

}  // namespace fdtess
