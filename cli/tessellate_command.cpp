// `fdtess tessellate`: read, build, tessellate into the writer, report.
#include "tessellate_command.h"

#include <sys/resource.h>
#include <sys/stat.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <nlohmann/json.hpp>

#include "allocator.h"
#include "commands.h"
#include "interrupts.h"
#include "tessellate_options.h"
#include "io/read_input.h"
#include "mesh/control_mesh.h"
#include "mesh/topology_report.h"
#include "out/mesh_writer.h"
#include "out/output_file.h"
#include "tess/face_plan.h"
#include "tess/tessellator.h"
#include "util/error.h"

namespace fdtess::cli {
namespace {

// A device or FIFO, which has no extension to name a format.
bool is_special_file(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode);
}

// --format, else the output's extension, else GLB for standard output and devices.
OutputFormat output_format(const TessellateOptions& o) {
  if (!o.format.empty()) return parse_output_format(o.format);
  if (o.output == "-") return OutputFormat::kGlb;
  if (const auto f = output_format_from_path(o.output)) return *f;
  if (is_special_file(o.output)) return OutputFormat::kGlb;
  throw UsageError("cannot tell the output format from '" + o.output +
                   "': name it .glb, .gltf, .obj or .ply, or give --format");
}

std::string display_name(const std::string& path) { return path == "-" ? "<stdin>" : path; }

void print_warnings(const PolygonSoup& soup) {
  for (const std::string& w : soup.warnings) std::cerr << "fdtess: warning: " << w << "\n";
}

// `report`: the control mesh's, made before the tessellator took its connectivity.
void print_stats(const ControlMesh& control, const TopologyReport& report, const Tessellator& tessellator,
                 int depth, UvMode uv, const WriteResult& written, double seconds) {
  const Tessellator::PatchCounts patches = tessellator.patch_counts();
  nlohmann::json j;
  j["input_faces"] = control.soup.faces();
  j["patches_regular"] = patches.regular;
  j["patches_irregular"] = patches.irregular;
  j["extraordinary_vertices"] = report.extraordinary_vertices.value_or(0);
  j["depth"] = depth;
  j["uv"] = tessellator.has_uvs();
  j["uv_mode"] = uv_mode_name(uv);
  j["uv_seam_edges"] = tessellator.uv_seam_edges();
  j["output_vertices"] = written.vertices;
  j["output_triangles"] = written.triangles;
  j["output_bytes"] = written.bytes;
  j["seconds"] = seconds;
  j["peak_rss_bytes"] = peak_rss_bytes();
  std::cerr << j.dump() << "\n";
}

// "0.42 s".
std::string seconds_text(std::chrono::steady_clock::time_point since) {
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
  char text[32];
  std::snprintf(text, sizeof text, "%.2f s", s);
  return text;
}

void say(const TessellateOptions& options, const std::string& line) {
  if (options.verbose) std::cerr << "fdtess: " << line << "\n";
}

// The plan, and the seconds the two serial stages before the output took: building the control
// mesh, and the tessellator's set-up (quad mesh, creases, numbering, face plans).
void say_plan(const TessellateOptions& options, const Tessellator& tessellator,
              const std::string& build_seconds, const std::string& setup_seconds) {
  if (!options.verbose) return;
  const Tessellator::PatchCounts patches = tessellator.patch_counts();
  const int n = tessellator.lattice_size();
  say(options, "depth " + std::to_string(options.depth) + ": " +
                   std::to_string(tessellator.faces()) + " patches (" +
                   std::to_string(patches.regular) + " regular, " +
                   std::to_string(patches.irregular) + " irregular) of " + std::to_string(n) +
                   " x " + std::to_string(n) + " quads, on " + std::to_string(options.threads) +
                   (options.threads == 1 ? " thread" : " threads") + " (control mesh " +
                   build_seconds + ", set-up " + setup_seconds + ")");
}

}  // namespace

std::uint64_t peak_rss_bytes() {
  struct rusage usage {};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<std::uint64_t>(usage.ru_maxrss) * 1024;  // Linux reports KiB
}

int run_tessellate(const TessellateOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const OutputFormat format = output_format(options);
  if (converts_asset(options, format)) return run_asset_conversion(options, format);
  ReadOptions read;
  if (!options.input_format.empty()) read.format = parse_input_format(options.input_format);
  read.allow_external_paths = options.allow_external_paths;

  PolygonSoup soup = read_input(options.input, read);
  if (!options.quiet) print_warnings(soup);
  if (converts_obj_asset(options, format, soup)) return run_obj_asset_conversion(options, format, soup);
  const BoundaryMode boundary =
      options.boundary.value_or(soup.boundary_tag.value_or(BoundaryMode::kEdgeAndCorner));
  say(options, "read " + display_name(options.input) + ": " + std::to_string(soup.faces()) +
                   " faces (" + seconds_text(start) + ")");
  const auto build_start = std::chrono::steady_clock::now();
  ControlMesh control = build_control_mesh(std::move(soup));
  const std::string build_seconds = seconds_text(build_start);
  std::optional<TopologyReport> report;
  if (options.stats) {
    TopologyOptions topology;
    topology.boundary = boundary;
    report = report_topology(control, topology);
  }

  TessellationOptions tess;
  tess.depth = options.depth;
  tess.boundary = boundary;
  tess.crease_method = options.crease_method;
  tess.uv = options.uv;
  tess.normals = true;
  tess.threads = options.threads;
  const auto setup_start = std::chrono::steady_clock::now();
  // The tessellator takes an all-quad mesh's connectivity instead of copying it: only the soup
  // is read from here on.
  const Tessellator tessellator(control, tess, ControlMeshUse::kTake);
  say_plan(options, tessellator, build_seconds, seconds_text(setup_start));
  end_of_loading();

  ProgressBar bar("faces", progress_enabled(options.progress));
  WriteOptions write;
  write.path = options.output;
  write.format = format;
  write.triangles = options.triangles;
  write.max_output_bytes = options.max_output_bytes;
  apply_draco_options(options.draco, write);
  write.cancelled = [] { return interrupted(); };
  if (bar.enabled())
    write.progress = [&bar](std::uint64_t done, std::uint64_t total) { bar.update(done, total); };
  const auto write_start = std::chrono::steady_clock::now();
  WriteResult written;
  if (const auto stopped = run_output_stage(bar, [&] { written = write_tessellation(tessellator, write); }))
    return *stopped;
  say(options, "wrote " + (options.output == "-" ? std::string("<stdout>") : options.output) +
                   " (" + output_format_name(format) + "): " + std::to_string(written.vertices) +
                   " vertices, " + std::to_string(written.triangles) + " triangles, " +
                   std::to_string(written.bytes) + " bytes" +
                   (write.draco ? ", Draco-compressed" : "") +
                   (written.bounds_pass ? ", bounds found by a first pass" : "") + " (" +
                   seconds_text(write_start) + ")");
  if (options.stats) {
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    print_stats(control, *report, tessellator, options.depth, options.uv, written, seconds);
  }
  return static_cast<int>(ExitCode::kOk);
}

Command add_tessellate_command(CLI::App& parent) {
  auto flags = std::make_shared<TessellateFlags>();
  TessellateOptions& o = flags->options;
  CLI::App* app = parent.add_subcommand(
      "tessellate", "Tessellate the limit surface of a control mesh into a .glb, .gltf, .obj or .ply");
  app->add_option("INPUT", o.input, "Input mesh: an .obj, .gltf or .glb file, or - for standard input")
      ->required();
  app->add_option("-o,--output", o.output,
                  "Output file (.glb, .gltf, .obj or .ply), or - for standard output")
      ->required();
  app->add_option("-j,--threads", o.threads,
                  "Tessellate on N threads (default 1); the output is byte-identical for every N")
      ->check(CLI::Range(1, kMaxThreads));
  add_report_options(*app, o.verbose, o.progress);
  add_tessellate_options(*app, *flags);
  return {app, [flags] { return run_tessellate(resolve(*flags)); }};
}

}  // namespace fdtess::cli
