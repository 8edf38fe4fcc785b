#include "mesh/memory_estimate.h"

#include <algorithm>

namespace fdtess {
namespace {

// The process before it reads anything: code, libraries, allocator arenas, stack.
constexpr std::uint64_t kProcessBytes = std::uint64_t{8} << 20;
// Per corner: the soup (an index, and a share of the face's offset and origin), the CGAL
// Surface_mesh's halfedge pair and its properties, the quad mesh's tables, and the writer's
// lattice numbering; per vertex, its position in the soup and in the mesh, and its flags.
// Fitted to the 200k-quad cube sphere (803,736 corners, 200,936 vertices): 53.8 MiB at depths
// 1 to 5, -j 1, where these give 54.0 MiB.
constexpr std::uint64_t kBytesPerCorner = 50;
constexpr std::uint64_t kBytesPerVertex = 40;
// One Catmull-Clark step first: the quad mesh has one quad per input corner. Fitted to the
// same sphere with each quad cut in two triangles (1,205,604 corners): 239.7 MiB.
constexpr std::uint64_t kBytesPerRefinedCorner = 145;
// Texture coordinates: the UV mesh (uv_mesh.h) and its quad mesh, a second copy of the
// topology. Fitted to the quad sphere with a UV per vertex: 101.2 MiB, 47.4 MiB more.
constexpr std::uint64_t kBytesPerUvCorner = 62;
// A glTF file is held whole, then parsed into buffers of about its size, while the soup is
// built from them.
constexpr std::uint64_t kWholeFileCopies = 3;
// The plan tables of faces at extraordinary vertices, at most 1 MiB per tessellator
// (FacePlanCache::kDefaultCapacityBytes), and a second tessellator's with texture coordinates.
constexpr std::uint64_t kPlanTableBytes = std::uint64_t{1} << 20;
// Each extra tessellation thread keeps a bounded number of recorded chunks in flight (measured:
// 13 MiB more at -j 2 than -j 1 from depth 8 on, the same at depth 10).
constexpr std::uint64_t kBytesPerExtraThread = std::uint64_t{16} << 20;

}  // namespace

MemoryEstimateInput memory_estimate_input(const PolygonSoup& soup, int threads) {
  MemoryEstimateInput in;
  in.vertices = soup.positions.size();
  in.faces = soup.faces();
  in.corners = soup.face_vertices.size();
  for (std::size_t f = 0; f < soup.faces() && !in.refined; ++f) in.refined = soup.face_size(f) != 4;
  in.uvs = !soup.corner_uv.empty();
  in.threads = threads;
  return in;
}

std::uint64_t predicted_peak_bytes(const MemoryEstimateInput& in) {
  std::uint64_t bytes = kProcessBytes + kBytesPerCorner * in.corners + kBytesPerVertex * in.vertices;
  if (in.refined) bytes += kBytesPerRefinedCorner * in.corners;
  if (in.uvs) bytes += kBytesPerUvCorner * in.corners;
  bytes += kPlanTableBytes * (in.uvs ? 2 : 1);
  bytes += kWholeFileCopies * in.whole_file_bytes;
  bytes += kBytesPerExtraThread * static_cast<std::uint64_t>(std::max(in.threads, 1) - 1);
  return bytes;
}

}  // namespace fdtess
