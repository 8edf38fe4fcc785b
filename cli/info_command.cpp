// `fdtess info`: read, analyse, build where possible, report.
#include "info_command.h"

#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <utility>

#include "allocator.h"
#include "commands.h"
#include "io/read_input.h"
#include "mesh/control_mesh.h"
#include "mesh/topology_report.h"
#include "mesh/uv_mesh.h"
#include "out/lattice_numbering.h"
#include "tess/tessellator.h"
#include "util/error.h"

namespace fdtess::cli {
namespace {

using nlohmann::json;

// The input's texture coordinates: whether it has any, and its UV seam edges (those of
// uv_mesh.h: different entries on the two sides), known only for a manifold input.
struct UvSummary {
  bool present = false;
  std::optional<std::size_t> seam_edges;
};

template <class T>
json or_null(const std::optional<T>& v) {
  return v ? json(*v) : json(nullptr);
}

json histogram_json(const std::map<std::size_t, std::size_t>& h) {
  json j = json::object();
  for (auto [key, count] : h) j[std::to_string(key)] = count;
  return j;
}

json report_json(const std::string& input, const TopologyReport& r, const UvSummary& uv,
                 const std::optional<int>& depth) {
  json j;
  j["input"] = input;
  j["manifold"] = r.manifold;
  j["vertices"] = r.vertices;
  j["unreferenced_vertices"] = r.unreferenced_vertices;
  j["edges"] = r.edges;
  j["faces"] = r.faces;
  j["face_sizes"] = histogram_json(r.face_sizes);
  j["boundary_loops"] = or_null(r.boundary_loops);
  j["components"] = r.components;
  j["euler_characteristic"] = r.euler_characteristic;
  j["genus"] = or_null(r.genus);
  j["valence_histogram"] = histogram_json(r.valence_histogram);
  j["boundary_interpolation"] = boundary_mode_name(r.boundary);
  j["extraordinary_vertices"] = or_null(r.extraordinary_vertices);
  j["interior_extraordinary_vertices"] = or_null(r.interior_extraordinary_vertices);
  j["texture_coordinates"] = uv.present;
  j["uv_seam_edges"] = or_null(uv.seam_edges);
  j["non_manifold"] = {
      {"found", r.problems},
      {"degenerate_faces", r.degenerate_faces},
      {"non_manifold_edges", r.non_manifold_edges},
      {"non_manifold_vertices", r.non_manifold_vertices},
      {"non_orientable_components", r.non_orientable_components},
      {"repaired", r.repairs},
      {"duplicate_faces", r.duplicate_faces},
      {"misoriented_faces", r.misoriented_faces},
  };
  if (depth) {
    j["depth"] = *depth;
    const bool have = r.output.has_value();
    j["refined_first"] = have ? json(r.output->refined_first) : json(nullptr);
    j["patches_regular"] = have ? json(r.output->patches_regular) : json(nullptr);
    j["patches_irregular"] = have ? json(r.output->patches_irregular) : json(nullptr);
    j["output_vertices"] = have ? json(r.output->vertices) : json(nullptr);
    j["output_triangles"] = have ? json(r.output->triangles) : json(nullptr);
  }
  return j;
}

// "1 edge", "3 edges".
std::string count_of(std::size_t n, const std::string& noun, const std::string& plural = "") {
  return std::to_string(n) + " " + (n == 1 ? noun : plural.empty() ? noun + "s" : plural);
}

std::string histogram_text(const std::map<std::size_t, std::size_t>& h) {
  std::string s;
  for (auto [key, count] : h)
    s += (s.empty() ? "" : ", ") + std::to_string(key) + ": " + std::to_string(count);
  return s.empty() ? "-" : s;
}

template <class T>
std::string text_or(const std::optional<T>& v, const char* unset) {
  return v ? std::to_string(*v) : std::string(unset);
}

void print_text(std::ostream& out, const std::string& input, const TopologyReport& r,
                const UvSummary& uv, const std::optional<int>& depth) {
  auto row = [&](const char* name, const std::string& value) {
    out << "  " << std::left << std::setw(24) << name << value << "\n";
  };
  const char* unset = r.manifold ? "- (has a boundary)" : "- (not a manifold surface)";
  out << input << "\n";
  row("vertices", std::to_string(r.vertices) +
                      (r.unreferenced_vertices
                           ? " (and " + std::to_string(r.unreferenced_vertices) + " unreferenced)"
                           : ""));
  row("edges", std::to_string(r.edges));
  row("faces", std::to_string(r.faces) + " (corners: " + histogram_text(r.face_sizes) + ")");
  row("components", std::to_string(r.components));
  row("boundary loops", text_or(r.boundary_loops, "- (not a manifold surface)"));
  row("euler characteristic", std::to_string(r.euler_characteristic));
  row("genus", text_or(r.genus, unset));
  row("valences", histogram_text(r.valence_histogram));
  row("boundary rule", boundary_mode_name(r.boundary));
  row("extraordinary vertices",
      r.extraordinary_vertices ? std::to_string(*r.extraordinary_vertices) + " (interior " +
                                     std::to_string(*r.interior_extraordinary_vertices) + ")"
                               : "- (not a manifold surface)");
  row("texture coordinates", !uv.present    ? "none"
                             : uv.seam_edges ? "yes, " + count_of(*uv.seam_edges, "seam edge")
                                             : "yes");
  if (r.problems.empty()) {
    row("non-manifold", "none");
  } else {
    row("non-manifold", count_of(r.non_manifold_edges, "edge") + ", " +
                            count_of(r.non_manifold_vertices, "vertex", "vertices") + ", " +
                            count_of(r.degenerate_faces, "degenerate face") + ", " +
                            count_of(r.non_orientable_components, "one-sided component"));
    for (const std::string& p : r.problems) out << "    " << p << "\n";
  }
  if (!r.manifold) {
    row("repairs", "not attempted (" + count_of(r.duplicate_faces, "duplicate face") + ", " +
                       count_of(r.misoriented_faces, "misoriented face") + ")");
  } else if (r.repairs.empty()) {
    row("repairs", "none");
  } else {
    row("repairs", count_of(r.duplicate_faces, "duplicate face") + " removed, " +
                       count_of(r.misoriented_faces, "face") + " reversed");
    for (const std::string& p : r.repairs) out << "    " << p << "\n";
  }
  if (!depth) return;
  out << "at depth " << *depth << "\n";
  if (!r.output) {
    row("output", "- (cannot be tessellated)");
    return;
  }
  const OutputCounts& o = *r.output;
  if (o.refined_first) row("first level", "one Catmull-Clark step (the mesh has non-quad faces)");
  row("patches", std::to_string(o.patches_regular) + " regular, " +
                     std::to_string(o.patches_irregular) + " irregular");
  row("quads per patch side", std::to_string(o.quads_per_side));
  row("output", std::to_string(o.vertices) + " vertices, " + std::to_string(o.triangles) +
                    " triangles");
}

std::optional<InputFormat> forced_format(const std::string& name) {
  if (name.empty()) return std::nullopt;
  return parse_input_format(name);
}

// The output counts exactly as `tessellate` writes them (with its default options) when the
// topology's formula does not know them: a UV seam's samples are written once per side and a
// hole's faces not at all.
// Takes the mesh's connectivity (ControlMeshUse::kTake): it is the last use of the mesh.
void count_as_written(ControlMesh& mesh, TopologyReport& report) {
  TessellationOptions o;
  o.depth = report.output->depth;
  o.boundary = report.boundary;
  const Tessellator tessellator(mesh, o, ControlMeshUse::kTake);
  const LatticeNumbering numbering(tessellator.welding_mesh(), tessellator.lattice_size());
  report.output->vertices = numbering.vertex_count();
  report.output->triangles = numbering.triangle_count();
}

}  // namespace

int run_info(const InfoOptions& options) {
  PolygonSoup soup = read_input(options.input, forced_format(options.input_format));
  for (const std::string& warning : soup.warnings)
    std::cerr << "fdtess: warning: " << warning << "\n";
  TopologyOptions topology_options;
  topology_options.boundary = options.boundary;
  topology_options.depth = options.depth;

  UvSummary uv;
  uv.present = !soup.corner_uv.empty();
  const SoupTopology analysis = analyse_soup_topology(soup);
  TopologyReport report;
  if (analysis.manifold()) {
    ControlMesh mesh = build_control_mesh(std::move(soup));
    end_of_loading();  // as `tessellate` does, so that the two load alike
    report = report_topology(mesh, topology_options);
    if (uv.present)
      uv.seam_edges = build_uv_mesh(mesh, UvMode::kBoundaries, report.boundary, false).seam_edges;
    if (report.output && (uv.present || !mesh.soup.holes.empty())) count_as_written(mesh, report);
  } else {
    report = report_soup_topology(soup, analysis, topology_options);
  }

  const std::string input = options.input == "-" ? "<stdin>" : options.input;
  if (options.json)
    std::cout << report_json(input, report, uv, options.depth).dump(2) << "\n";
  else
    print_text(std::cout, input, report, uv, options.depth);
  std::cout.flush();
  if (!std::cout) throw OutputError("cannot write to standard output");
  return static_cast<int>(ExitCode::kOk);
}

Command add_info_command(CLI::App& parent) {
  struct State {
    InfoOptions options;
    int depth = 0;
    std::string boundary;
    CLI::Option* depth_option = nullptr;
  };
  auto state = std::make_shared<State>();
  CLI::App* app = parent.add_subcommand("info", "Print the topology of a control mesh");
  app->add_option("INPUT", state->options.input,
                  "Input mesh: an .obj, .gltf or .glb file, or - for standard input")
      ->required();
  app->add_flag("--json", state->options.json, "Print one JSON object");
  state->depth_option =
      app->add_option("-d,--depth", state->depth,
                      "Also count patches and the output of tessellating at this depth")
          ->check(CLI::Range(0, kMaxInfoDepth));
  app->add_option("--boundary", state->boundary,
                  "Boundary rule for classifying boundary vertices (default: the file's "
                  "interpolateboundary tag, else edge-and-corner)")
      ->check(CLI::IsMember({"edge-only", "edge-and-corner"}));
  app->add_option("--input-format", state->options.input_format,
                  "Read INPUT as this format instead of guessing from its name and content")
      ->check(CLI::IsMember({"obj", "gltf", "glb"}));
  return {app, [state] {
            InfoOptions options = state->options;
            if (state->depth_option->count()) options.depth = state->depth;
            if (!state->boundary.empty())
              options.boundary = state->boundary == "edge-only" ? BoundaryMode::kEdgeOnly
                                                                : BoundaryMode::kEdgeAndCorner;
            return run_info(options);
          }};
}

}  // namespace fdtess::cli
