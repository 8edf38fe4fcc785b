// `fdtess tessellate` for a glTF asset: load the document, convert it (src/asset/), report.
#include <chrono>
#include <iostream>
#include <nlohmann/json.hpp>

#include "asset/asset_conversion.h"
#include "asset/obj_asset.h"
#include "interrupts.h"
#include "io/read_input.h"
#include "out/output_file.h"
#include "tessellate_command.h"
#include "util/error.h"

namespace fdtess::cli {
namespace {

std::optional<InputFormat> forced_format(const TessellateOptions& o) {
  if (o.input_format.empty()) return std::nullopt;
  return parse_input_format(o.input_format);
}

AssetOptions asset_options(const TessellateOptions& o, OutputFormat format) {
  AssetOptions a;
  a.tessellation.depth = o.depth;
  a.tessellation.boundary = o.boundary.value_or(BoundaryMode::kEdgeAndCorner);
  a.tessellation.crease_method = o.crease_method;
  a.tessellation.uv = o.uv;
  a.tessellation.threads = o.threads;
  a.write.path = o.output;
  a.write.format = format;
  a.write.max_output_bytes = o.max_output_bytes;
  a.write.cancelled = [] { return interrupted(); };
  a.copy_images = o.copy_images;
  a.warn = [quiet = o.quiet](const std::string& w) {
    if (!quiet) std::cerr << "fdtess: warning: " << w << "\n";
  };
  return a;
}

void print_stats(const TessellateOptions& o, const AssetResult& r, double seconds) {
  nlohmann::json j;
  j["input_faces"] = r.input_faces;
  j["patches_regular"] = r.regular;
  j["patches_irregular"] = r.irregular;
  j["depth"] = o.depth;
  j["uv_mode"] = uv_mode_name(o.uv);
  j["primitives_tessellated"] = r.tessellated;
  j["primitives_copied"] = r.copied;
  j["output_vertices"] = r.written.vertices;
  j["output_triangles"] = r.written.triangles;
  j["output_bytes"] = r.written.bytes;
  j["seconds"] = seconds;
  j["peak_rss_bytes"] = peak_rss_bytes();
  std::cerr << j.dump() << "\n";
}

}  // namespace

bool converts_asset(const TessellateOptions& o, OutputFormat format) {
  if (o.single_mesh || (format != OutputFormat::kGlb && format != OutputFormat::kGltf)) return false;
  const std::optional<InputFormat> input = input_format_of(o.input, forced_format(o));
  if (!input || *input == InputFormat::kObj) return false;
  if (o.draco.enabled) {
    // Draco output is written in chunks of one merged mesh (out/draco_writer.h).
    if (!o.quiet)
      std::cerr << "fdtess: warning: " << (o.input == "-" ? "<stdin>" : o.input)
                << ": with --draco the output is one merged mesh, without the asset's scene, "
                   "materials and textures\n";
    return false;
  }
  return true;
}

namespace {

int convert_document(const TessellateOptions& o, OutputFormat format, const GltfDocument& document,
                     std::chrono::steady_clock::time_point start) {
  AssetOptions options = asset_options(o, format);
  ProgressBar bar("faces", progress_enabled(o.progress));
  if (bar.enabled())
    options.write.progress = [&bar](std::uint64_t done, std::uint64_t total) { bar.update(done, total); };
  AssetResult result;
  if (const auto stopped = run_output_stage(bar, [&] { result = convert_asset(document, options); }))
    return *stopped;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (o.verbose)
    std::cerr << "fdtess: wrote " << OutputFile::name_of(o.output) << " (" << output_format_name(format)
              << "): " << result.tessellated << " primitive(s) tessellated, " << result.copied
              << " copied, " << result.written.vertices << " vertices, " << result.written.triangles
              << " triangles, " << result.written.bytes << " bytes"
              << (result.written.bounds_pass ? ", bounds found by a first pass" : "") << "\n";
  if (o.stats) print_stats(o, result, seconds);
  return static_cast<int>(ExitCode::kOk);
}

}  // namespace

int run_asset_conversion(const TessellateOptions& o, OutputFormat format) {
  const auto start = std::chrono::steady_clock::now();
  const InputFormat input = input_format_of(o.input, forced_format(o)).value_or(InputFormat::kGlb);
  const GltfDocument document = load_gltf_document(
      o.input, input == InputFormat::kGlb ? GltfContainer::kBinary : GltfContainer::kJson,
      o.allow_external_paths);
  return convert_document(o, format, document, start);
}

bool converts_obj_asset(const TessellateOptions& o, OutputFormat format, const PolygonSoup& soup) {
  if (o.single_mesh || o.draco.enabled || soup.face_material.empty()) return false;
  return format == OutputFormat::kGlb || format == OutputFormat::kGltf;
}

int run_obj_asset_conversion(const TessellateOptions& o, OutputFormat format, const PolygonSoup& soup) {
  return convert_document(o, format, obj_asset_document(soup), std::chrono::steady_clock::now());
}

}  // namespace fdtess::cli
