#pragma once
// The tessellator: evaluates the Catmull-Clark limit surface of a control mesh on a uniform
// lattice of 2^depth x 2^depth quads per face, by forward differencing of regular patches and
// local splitting of irregular ones (docs/ALGORITHM.md), streaming samples to a SampleSink.
// Memory: the quad mesh (O(input)) plus O(max valence) per run and the tables of irregular
// faces' plans (face_plan_cache.h), which have a fixed capacity; nothing grows with the depth.
#include <array>
#include <cstddef>
#include <memory>
#include <optional>
#include <vector>

#include "subd/quad_mesh.h"
#include "subd/uv_mode.h"
#include "tess/sample_sink.h"
#include "tess/seam_sources.h"

namespace fdtess {

class FacePlanCache;
class LayoutCounts;
struct UvMesh;

struct TessellationOptions {
  int depth = 3;  // 0..kMaxDepth; at least 1 for a mesh with non-quad faces
  BoundaryMode boundary = BoundaryMode::kEdgeAndCorner;
  bool normals = true;
  // Worker threads for run(); the output is bit-identical for every count
  // (parallel_tessellation.h).
  int threads = 1;
  // Honour the mesh's `t crease` and `t corner` tags (false: every edge and vertex smooth).
  bool creases = true;
  // How semi-sharp creases decay; unset: the mesh's `t creasemethod` tag, else uniform.
  std::optional<CreaseMethod> crease_method = std::nullopt;
  // How texture coordinates are subdivided (uv_mode.h); ignored when the mesh has none.
  UvMode uv = UvMode::kBoundaries;
  // Most bytes the tables of irregular faces' plans may hold (face_plan_cache.h); 0 plans
  // every irregular face afresh. The output is the same to rounding either way, and the same
  // to the bit for every capacity other than 0.
  std::size_t plan_cache_bytes = std::size_t{1} << 20;
};

// What a Tessellator may do with the control mesh it is made from.
enum class ControlMeshUse {
  kCopy,  // leave it as it is: an all-quad mesh's connectivity is copied into the quad mesh
  kTake,  // an all-quad mesh's Surface_mesh becomes the quad mesh, leaving control.mesh empty
          // (its soup stays); no second copy of the largest array of a run
};

class Tessellator {
 public:
  // Throws UsageError when the depth is out of range for this mesh.
  Tessellator(const ControlMesh& control, const TessellationOptions& options);
  // The same, taking the control mesh's connectivity when `use` says so.
  Tessellator(ControlMesh& control, const TessellationOptions& options, ControlMeshUse use);

  const QuadMesh& quad_mesh() const { return quads_; }
  // Quads per side of each face of quad_mesh().
  int lattice_size() const { return 1 << face_depth_; }
  std::size_t faces() const { return quads_.mesh.num_faces(); }
  // Whether samples carry texture coordinates (SampleSpan::uvs).
  bool has_uvs() const { return has_uvs_; }
  // The topology by which faces share samples in the output: quad_mesh() cut open along the
  // UV seams when there are texture coordinates (a seam sample is written once per side),
  // else quad_mesh() itself. Same faces, same corner order as quad_mesh().
  const QuadMesh& welding_mesh() const;
  // Edges of the control mesh with different texture coordinates on their two sides.
  std::size_t uv_seam_edges() const { return uv_seam_edges_; }
  int threads() const { return options_.threads; }

  // Tessellates faces [first, last) of the quad mesh into `sink`, in face order, on
  // options.threads threads.
  void run(SampleSink& sink, std::size_t first, std::size_t last) const;
  void run(SampleSink& sink) const { run(sink, 0, faces()); }

  // Counts of regular and irregular faces of the quad mesh (irregular ones are split).
  struct PatchCounts {
    std::size_t regular = 0, irregular = 0;
  };
  PatchCounts patch_counts() const;

 private:
  friend class TessellationWorker;
  // `owner`: &control when its mesh may be taken (ControlMeshUse::kTake), else null.
  void build(const ControlMesh& control, ControlMesh* owner);
  void set_up_uvs(const PolygonSoup& soup, UvMesh&& uv);
  QuadMesh quads_;
  TessellationOptions options_;
  // Texture coordinates: smooth modes tessellate the UV mesh (uv_mesh.h) with a tessellator of
  // its own; the linear mode interpolates each face's four corner UVs (uv_quads_ is then the
  // welding topology only).
  bool has_uvs_ = false;
  std::size_t uv_seam_edges_ = 0;
  std::unique_ptr<Tessellator> uv_tessellator_;
  QuadMesh uv_quads_;
  std::vector<std::array<Vec2r, 4>> linear_uvs_;
  SeamSources seams_;
  int face_depth_;
  int max_valence_ = 4;
  CreaseMethod crease_method_ = CreaseMethod::kUniform;
  // Shared by the run's workers (it locks); a shared_ptr, whose deleter is fixed where the
  // cache is made, so this header needs only its name.
  std::shared_ptr<FacePlanCache> plan_cache_;
  // The faces per set of corner valences, which leave the rare ones without a table
  // (extraordinary_plans.h); null with the tables off.
  std::shared_ptr<const LayoutCounts> layout_counts_;
};

// The per-thread state of a tessellation: reusable buffers reserved for the mesh's largest
// valence. Tessellator::run makes one; a parallel run makes one per thread.
class TessellationWorker {
 public:
  explicit TessellationWorker(const Tessellator& tessellator);
  // `own_values_only`: positions and normals as this face computes them, without texture
  // coordinates or values taken across seams (what a seam's owner face gives).
  TessellationWorker(const Tessellator& tessellator, bool own_values_only);
  ~TessellationWorker();
  TessellationWorker(const TessellationWorker&) = delete;
  TessellationWorker& operator=(const TessellationWorker&) = delete;

  // Whole faces [first, last), in order.
  void run(SampleSink& sink, std::size_t first, std::size_t last);
  // Rows [row_begin, row_end) of one face: begin_face comes with row 0 and end_face with the
  // last row, so consecutive bands of a face replay exactly as a whole-face run.
  void run_rows(SampleSink& sink, std::size_t face, int row_begin, int row_end);

 private:
  struct State;
  const Tessellator& tess_;
  std::unique_ptr<State> state_;
};

}  // namespace fdtess
