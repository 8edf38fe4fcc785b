// `fdtess tessellate`: read, build, tessellate into the writer, report.
#include "tessellate_command.h"

#include <sys/resource.h>
#include <sys/stat.h>

#include <chrono>
#include <csignal>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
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

volatile std::sig_atomic_t g_interrupted = 0;

extern "C" void on_interrupt(int) { g_interrupted = 1; }

// From here on SIGINT and SIGTERM ask the writer to stop (it removes the partial output); a
// second one ends the process at once.
void catch_interrupts() {
  struct sigaction action {};
  action.sa_handler = on_interrupt;
  action.sa_flags = SA_RESETHAND;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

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

void print_warnings(const PolygonSoup& soup, const std::string& input) {
  for (const std::string& w : soup.warnings) std::cerr << "fdtess: warning: " << w << "\n";
  if (!soup.creases.empty() || !soup.corners.empty())
    std::cerr << "fdtess: warning: " << display_name(input) << ": " << soup.creases.size()
              << " crease and " << soup.corners.size()
              << " corner tags are not yet honoured; tessellating as smooth\n";
}

std::uint64_t peak_rss_bytes() {
  struct rusage usage {};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<std::uint64_t>(usage.ru_maxrss) * 1024;  // Linux reports KiB
}

void print_stats(const ControlMesh& control, const Tessellator& tessellator, int depth,
                 BoundaryMode boundary, const WriteResult& written, double seconds) {
  TopologyOptions topology;
  topology.boundary = boundary;
  const TopologyReport report = report_topology(control, topology);
  const Tessellator::PatchCounts patches = tessellator.patch_counts();
  nlohmann::json j;
  j["input_faces"] = control.soup.faces();
  j["patches_regular"] = patches.regular;
  j["patches_irregular"] = patches.irregular;
  j["extraordinary_vertices"] = report.extraordinary_vertices.value_or(0);
  j["depth"] = depth;
  j["output_vertices"] = written.vertices;
  j["output_triangles"] = written.triangles;
  j["output_bytes"] = written.bytes;
  j["seconds"] = seconds;
  j["peak_rss_bytes"] = peak_rss_bytes();
  std::cerr << j.dump() << "\n";
}

}  // namespace

int run_tessellate(const TessellateOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const OutputFormat format = output_format(options);
  std::optional<InputFormat> input_format;
  if (!options.input_format.empty()) input_format = parse_input_format(options.input_format);

  PolygonSoup soup = read_input(options.input, input_format);
  if (!options.quiet) print_warnings(soup, options.input);
  const BoundaryMode boundary =
      options.boundary.value_or(soup.boundary_tag.value_or(BoundaryMode::kEdgeAndCorner));
  const ControlMesh control = build_control_mesh(std::move(soup));

  TessellationOptions tess;
  tess.depth = options.depth;
  tess.boundary = boundary;
  tess.normals = true;
  tess.threads = options.threads;
  const Tessellator tessellator(control, tess);

  WriteOptions write;
  write.path = options.output;
  write.format = format;
  write.triangles = options.triangles;
  write.cancelled = [] { return g_interrupted != 0; };
  ignore_sigpipe();
  catch_interrupts();
  WriteResult written;
  try {
    written = write_tessellation(tessellator, write);
  } catch (const OutputClosed&) {
    return static_cast<int>(ExitCode::kOutputError);  // the reader is gone: nothing to tell
  } catch (const Interrupted&) {
    std::cerr << "fdtess: interrupted\n";
    return static_cast<int>(ExitCode::kInterrupted);
  }
  if (options.stats) {
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    print_stats(control, tessellator, options.depth, boundary, written, seconds);
  }
  return static_cast<int>(ExitCode::kOk);
}

Command add_tessellate_command(CLI::App& parent) {
  struct State {
    TessellateOptions options;
    std::string boundary;
  };
  auto state = std::make_shared<State>();
  TessellateOptions& o = state->options;
  CLI::App* app = parent.add_subcommand(
      "tessellate", "Tessellate the limit surface of a control mesh into a .glb, .gltf, .obj or .ply");
  app->add_option("INPUT", o.input, "Input mesh: an .obj, .gltf or .glb file, or - for standard input")
      ->required();
  app->add_option("-o,--output", o.output,
                  "Output file (.glb, .gltf, .obj or .ply), or - for standard output")
      ->required();
  app->add_option("-d,--depth", o.depth,
                  "Subdivision depth: 2^depth x 2^depth quads per face (default " +
                      std::to_string(kDefaultTessellateDepth) + ")")
      ->check(CLI::Range(0, kMaxDepth));
  app->add_option("--format", o.format,
                  "Output format, instead of the output's extension (glb for standard output)")
      ->check(CLI::IsMember({"glb", "gltf", "obj", "ply"}));
  app->add_flag("--triangles", o.triangles, "OBJ and PLY: write two triangles per quad");
  app->add_option("--boundary", state->boundary,
                  "Boundary interpolation (default: the file's interpolateboundary tag, else "
                  "edge-and-corner)")
      ->check(CLI::IsMember({"edge-only", "edge-and-corner"}));
  app->add_option("--input-format", o.input_format,
                  "Read INPUT as this format instead of guessing from its name and content")
      ->check(CLI::IsMember({"obj", "gltf", "glb"}));
  app->add_flag("--stats", o.stats, "Print one JSON object of counts, time and memory on stderr");
  app->add_flag("-q,--quiet", o.quiet, "Print no warnings");
  app->add_option("-j,--threads", o.threads,
                  "Tessellate on N threads (default 1); the output is byte-identical for every N")
      ->check(CLI::Range(1, 256));
  return {app, [state] {
            TessellateOptions options = state->options;
            if (!state->boundary.empty())
              options.boundary = state->boundary == "edge-only" ? BoundaryMode::kEdgeOnly
                                                                : BoundaryMode::kEdgeAndCorner;
            return run_tessellate(options);
          }};
}

}  // namespace fdtess::cli
