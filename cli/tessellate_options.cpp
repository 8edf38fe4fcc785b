#include "tessellate_options.h"

#include "tess/face_plan.h"

namespace fdtess::cli {
namespace {

std::vector<std::string> uv_mode_names() {
  std::vector<std::string> names;
  for (UvMode m : kAllUvModes) names.push_back(uv_mode_name(m));
  return names;
}

}  // namespace

CLI::App& add_tessellate_options(CLI::App& app, TessellateFlags& flags) {
  TessellateOptions& o = flags.options;
  CLI::App& group = *app.add_option_group("Tessellation");
  group
      .add_option("-d,--depth", o.depth,
                  "Subdivision depth: 2^depth x 2^depth quads per face (default " +
                      std::to_string(kDefaultTessellateDepth) + ")")
      ->check(CLI::Range(0, kMaxDepth));
  group
      .add_option("--format", o.format,
                  "Output format (default: the output's extension; glb for standard output and for "
                  "batch)")
      ->check(CLI::IsMember({"glb", "gltf", "obj", "ply"}));
  group.add_flag("--triangles", o.triangles, "OBJ and PLY: write two triangles per quad");
  group
      .add_option("--boundary", flags.boundary,
                  "Boundary interpolation (default: the file's interpolateboundary tag, else "
                  "edge-and-corner)")
      ->check(CLI::IsMember({"edge-only", "edge-and-corner"}));
  group
      .add_option("--crease-method", flags.crease_method,
                  "How semi-sharp creases decay (default: the file's creasemethod tag, else "
                  "uniform)")
      ->check(CLI::IsMember({"uniform", "chaikin"}));
  group
      .add_option("--uv", flags.uv,
                  "How texture coordinates are subdivided: linear, boundaries (UV island borders "
                  "linear, the rest smooth), corners-only, corners-plus1, corners-plus2, smooth; "
                  "none writes none (default " + std::string(uv_mode_name(UvMode::kBoundaries)) + ")")
      ->check(CLI::IsMember(uv_mode_names()));
  group
      .add_option("--input-format", o.input_format,
                  "Read the input as this format instead of guessing from its name and content")
      ->check(CLI::IsMember({"obj", "gltf", "glb"}));
  group.add_flag("--allow-external-paths", o.allow_external_paths,
                 "glTF: read buffers and images outside the input's folder (absolute paths, ..)");
  group
      .add_option("--max-output-bytes", o.max_output_bytes,
                  "Refuse an output predicted to be larger (default 16GiB; units such as 500MB, "
                  "2GiB)")
      ->transform(CLI::AsSizeValue(true));
  group.add_flag("--copy-images", o.copy_images,
                 "glTF asset conversion: copy image files beside the output (default: refer to "
                 "them relative to it)");
  group.add_flag("--single-mesh", o.single_mesh,
                 "glTF input: write every primitive as one merged mesh, without the asset's "
                 "scene, materials and textures");
  group.add_flag("--stats", o.stats, "Print one JSON object of counts, time and memory per input");
  group.add_flag("-q,--quiet", o.quiet, "Print no warnings");
  add_draco_options(group, o.draco);
  return group;
}

TessellateOptions resolve(const TessellateFlags& flags) {
  TessellateOptions options = flags.options;
  if (!flags.boundary.empty())
    options.boundary =
        flags.boundary == "edge-only" ? BoundaryMode::kEdgeOnly : BoundaryMode::kEdgeAndCorner;
  if (!flags.crease_method.empty())
    options.crease_method = flags.crease_method == "chaikin" ? CreaseMethod::kChaikin : CreaseMethod::kUniform;
  if (!flags.uv.empty()) options.uv = parse_uv_mode(flags.uv).value_or(UvMode::kBoundaries);
  return options;
}

std::vector<std::string> given_arguments(const CLI::App& group) {
  std::vector<std::string> args;
  for (const CLI::Option* option : group.get_options()) {
    if (option->count() == 0) continue;
    const std::string name = option->get_name();  // the long name where there is one
    if (option->get_items_expected_max() == 0) {
      for (std::size_t k = 0; k < option->count(); ++k) args.push_back(name);
    } else {
      for (const std::string& value : option->results()) args.push_back(name + "=" + value);
    }
  }
  return args;
}

void add_report_options(CLI::App& app, bool& verbose, ProgressMode& progress) {
  app.add_flag("-v,--verbose", verbose, "Say what is being done, on stderr");
  CLI::Option* on = app.add_flag_callback(
      "--progress", [&progress] { progress = ProgressMode::kAlways; },
      "Draw a progress bar on stderr even when it is not a terminal");
  CLI::Option* off = app.add_flag_callback(
      "--no-progress", [&progress] { progress = ProgressMode::kNever; },
      "Draw no progress bar, even on a terminal");
  on->excludes(off);
}

}  // namespace fdtess::cli
