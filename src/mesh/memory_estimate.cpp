#include "mesh/memory_estimate.h"

#include <algorithm>

namespace fdtess {
namespace {

// The process before it reads anything: code, libraries, allocator arenas, stack.
constexpr std::uint64_t kProcessBytes = std::uint64_t{8} << 20;
// Per corner: the soup (an index and a share of the face's offset and origin), the CGAL
// Surface_mesh halfedge pair and its properties, the quad mesh's copy, and the writer's
// lattice numbering. Fitted to the 200k-quad cube-sphere (about 200 bytes a corner measured).
constexpr std::uint64_t kBytesPerCorner = 200;
// Per vertex: position in the soup, the CGAL point and connectivity, the quad mesh's copy.
constexpr std::uint64_t kBytesPerVertex = 96;
// One Catmull-Clark step first: the quad mesh has one quad per input corner (measured on a
// triangulated cube-sphere: about 60 bytes a corner more than an all-quad input).
constexpr std::uint64_t kBytesPerRefinedCorner = 80;
// Texture coordinates: the UV mesh (uv_mesh.h) and its quad mesh, a second copy of the
// topology (measured on the 200k-quad cube-sphere with a UV per vertex: 80 bytes a corner).
constexpr std::uint64_t kBytesPerUvCorner = 80;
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
