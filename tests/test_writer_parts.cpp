// The writers' shared parts (out/vertex_stream.h, out/lattice_numbering.h, out/binary_stream.h,
// out/output_file.h): each fast path gives exactly what its one-at-a-time specification gives.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "out/binary_stream.h"
#include "out/lattice_numbering.h"
#include "out/output_file.h"
#include "out/ply_writer.h"
#include "out/vertex_stream.h"
#include "tess_test_support.h"

namespace fdtess {
namespace {

using testing::load_mesh;

bool same_bits(const FloatVertex& a, const FloatVertex& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Samples with the awkward values: zero normals of either sign, a tiny non-zero component, a
// NaN, values that round, v = 1 - g.
struct Samples {
  std::vector<Vec3r> positions, normals;
  std::vector<Vec2r> uvs;
};
Samples awkward_samples() {
  Samples s;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Vec3r normals[] = {{0, 0, 1}, {0, 0, 0}, {-0.0, 0, -0.0}, {1e-50, 1, 0},
                           {0.6, 0.8, 0}, {nan, 0, 0}, {-1, 0, 0}, {0.1, 0.2, std::sqrt(0.95)}};
  for (int k = 0; k < 40; ++k) {
    s.positions.push_back({0.1 * k + 1e-9, -1.0 / (k + 3), 1e30 * k});
    s.normals.push_back(normals[k % 8]);
    s.uvs.push_back({k / 39.0, 1.0 - double(float(k / 7.0))});
  }
  return s;
}

TEST(FloatVertices, GiveTheBitsOfFloatVertexForEveryKindOfSpan) {
  const Samples data = awkward_samples();
  for (const bool normals : {true, false})
    for (const bool uvs : {true, false})
      for (const UvOrigin origin : {UvOrigin::kBottom, UvOrigin::kTop}) {
        SCOPED_TRACE(std::string(normals ? "normals" : "no normals") + (uvs ? ", uvs" : ", no uvs") +
                     (origin == UvOrigin::kTop ? ", top" : ", bottom"));
        SampleSpan s;
        s.count = static_cast<int>(data.positions.size());
        s.positions = data.positions.data();
        s.normals = normals ? data.normals.data() : nullptr;
        s.uvs = uvs ? data.uvs.data() : nullptr;
        // Every start and length, so that the steps of four samples and the rest start
        // anywhere; the record after the range must be left alone.
        for (int k0 = 0; k0 < 5; ++k0)
          for (int k1 = k0; k1 <= s.count; ++k1) {
            std::vector<FloatVertex> fast(k1 - k0 + 1);
            const FloatVertex guard{{7, 7, 7}, {7, 7, 7}, {7, 7}};
            fast.back() = guard;
            float_vertices(s, k0, k1, origin, fast.data());
            for (int k = k0; k < k1; ++k)
              ASSERT_TRUE(same_bits(fast[k - k0], float_vertex(s, k, origin))) << "samples " << k0 << ".." << k1 << ", sample " << k;
            ASSERT_TRUE(same_bits(fast.back(), guard)) << "samples " << k0 << ".." << k1 << " wrote past the range";
          }
      }
}

TEST(FloatVertices, GiveTheSameBitsWhenTheSpanPromisesUnitNormals) {
  std::vector<Vec3r> positions, normals;
  for (int k = 0; k < 21; ++k) {
    positions.push_back({0.3 * k, -1.0 / (k + 1), 7.0});
    const double a = 0.4 * k;
    normals.push_back({std::cos(a) * 0.6, std::sin(a) * 0.6, k % 2 ? 0.8 : -0.8});
  }
  normals[5] = {0, 0, 1};
  normals[6] = {-1, 0, 0};
  for (const bool uvs : {false, true}) {
    std::vector<Vec2r> uv(positions.size(), Vec2r{0.25, 0.75});
    SampleSpan s;
    s.count = static_cast<int>(positions.size());
    s.positions = positions.data();
    s.normals = normals.data();
    s.uvs = uvs ? uv.data() : nullptr;
    s.unit_normals = true;
    for (int k0 = 0; k0 < 4; ++k0) {
      std::vector<FloatVertex> fast(s.count - k0);
      float_vertices(s, k0, s.count, UvOrigin::kTop, fast.data());
      for (int k = k0; k < s.count; ++k)
        ASSERT_TRUE(same_bits(fast[k - k0], float_vertex(s, k, UvOrigin::kTop))) << "sample " << k;
    }
  }
}

TEST(VertexRecords, AreEachVertexStoredByStoreVertexLeForEveryRunLength) {
  std::vector<FloatVertex> run;
  for (int k = 0; k < 19; ++k)
    run.push_back({{float(k), -0.5f * k, 1e-3f * k}, {0.6f, float(k % 2), -0.8f}, {0.25f * k, float(k) / 19}});
  for (const bool uvs : {false, true})
    for (std::size_t count = 0; count <= run.size(); ++count) {
      const std::size_t bytes = vertex_bytes(uvs);
      std::vector<unsigned char> fast(count * bytes + 8, 0xa5), slow(count * bytes + 8, 0xa5);
      encode_vertex_records(std::span<const FloatVertex>(run).first(count), uvs, fast.data());
      for (std::size_t k = 0; k < count; ++k) store_vertex_le(slow.data() + k * bytes, run[k], uvs);
      EXPECT_EQ(fast, slow) << count << " vertices" << (uvs ? " with uvs" : "") << " (the 8 bytes after must stay)";
    }
}

TEST(FloatVertices, PutPlusZWhereTheNormalIsZeroAndKeepATinyComponent) {
  const Vec3r p{1, 2, 3};
  const Vec3r normals[] = {{0, 0, 0}, {-0.0, -0.0, -0.0}, {1e-50, 1, 0}};
  SampleSpan s;
  s.count = 3;
  const Vec3r positions[] = {p, p, p};
  s.positions = positions;
  s.normals = normals;
  FloatVertex v[3];
  float_vertices(s, 0, 3, UvOrigin::kBottom, v);
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(v[k].normal[0], 0.0f);
    EXPECT_EQ(v[k].normal[2], 1.0f) << "zero normal " << k << " becomes +Z";
  }
  EXPECT_EQ(v[2].normal[1], 1.0f);
  EXPECT_EQ(v[2].normal[2], 0.0f);
}

TEST(Bounds, AreTheMinimumAndMaximumOfEachCoordinate) {
  std::vector<FloatVertex> run;
  for (int k = 0; k < 37; ++k)
    run.push_back({{float(k % 5) - 2, float(k * k) / 7, -float(k)}, {9, 9, 9}, {float(k % 3), -float(k % 4)}});
  Bounds b;
  b.add(std::span<const FloatVertex>(run).first(20));
  b.add(std::span<const FloatVertex>(run).subspan(20));
  Bounds slow;
  for (const FloatVertex& v : run)
    for (int a = 0; a < 3; ++a) {
      slow.min[a] = std::min(slow.min[a], v.position[a]);
      slow.max[a] = std::max(slow.max[a], v.position[a]);
      if (a < 2) {
        slow.uv_min[a] = std::min(slow.uv_min[a], v.uv[a]);
        slow.uv_max[a] = std::max(slow.uv_max[a], v.uv[a]);
      }
    }
  EXPECT_EQ(b.min, slow.min);
  EXPECT_EQ(b.max, slow.max);
  EXPECT_EQ(b.uv_min, slow.uv_min);
  EXPECT_EQ(b.uv_max, slow.uv_max);
  EXPECT_EQ(b.min[0], -2.0f);
  EXPECT_EQ(b.max[2], 0.0f);
  EXPECT_EQ(b.uv_min[1], -3.0f);
}

const char* const kMeshes[] = {"data/cube.obj", "data/tri_ngon.obj", "data/open_grid.obj", "data/torus_4x4.obj"};

// Samples of a face's lattice, [j][i].
using SampleGrid = std::vector<std::vector<bool>>;

// The samples on the border elements `e` (corner k, and edge k's N-1 inner samples, as
// ElementBits name them), placed by the frame of lattice_numbering.h: the point at t along
// edge k is (t, 0), (N, t), (N-t, N), (0, N-t) for k = 0..3, and corner k is its point at t = 0.
SampleGrid samples_on(ElementBits e, int n) {
  SampleGrid on(n + 1, std::vector<bool>(n + 1, false));
  for (int k = 0; k < 4; ++k)
    for (int t = 0; t < n; ++t) {
      if (!(e & (t == 0 ? corner_bit(k) : edge_bit(k)))) continue;
      const int i[4] = {t, n, n - t, 0}, j[4] = {0, t, n, n - t};
      on[j[k]][i[k]] = true;
    }
  return on;
}

// The ownership rule of lattice_numbering.h, from the mesh alone: a hole owns nothing; any other
// face owns its interior samples, and each corner and each edge of which it is the
// lowest-numbered face that is not a hole.
SampleGrid owned_by_rule(const QuadMesh& q, std::uint32_t f, int n) {
  if (q.is_hole(f)) return SampleGrid(n + 1, std::vector<bool>(n + 1, false));
  const auto earlier = [&](std::uint32_t g) { return g < f && !q.is_hole(g); };
  ElementBits e = 0;
  for (int k = 0; k < 4; ++k) {
    const HalfedgeIndex h = q.face_halfedge(f, k);
    bool corner_taken = false;
    for (std::uint32_t g = 0; g < f; ++g) corner_taken |= earlier(g) && q.corner_number(g, q.mesh.source(h)) >= 0;
    if (!corner_taken) e |= corner_bit(k);
    const HalfedgeIndex o = q.mesh.opposite(h);
    if (q.mesh.is_border(o) || !earlier(static_cast<std::uint32_t>(q.mesh.face(o).idx()))) e |= edge_bit(k);
  }
  SampleGrid owned = samples_on(e, n);
  for (int j = 1; j < n; ++j)
    for (int i = 1; i < n; ++i) owned[j][i] = true;
  return owned;
}

// The samples of [begin, end) of row j that RowShare::for_each_run gives, one by one.
std::vector<int> run_samples(const LatticeNumbering::RowShare& share, int n, int begin, int end) {
  std::vector<int> kept;
  int last = -1;
  share.for_each_run(n, begin, end, [&](int a, int b) {
    EXPECT_LT(a, b) << "an empty run";
    EXPECT_GT(a, last) << "runs out of order";
    for (int i = a; i < b; ++i) kept.push_back(i);
    last = b - 1;
  });
  return kept;
}

// The samples of [begin, end) that a grid's row j marks.
std::vector<int> marked(const SampleGrid& grid, int j, int begin, int end) {
  std::vector<int> kept;
  for (int i = begin; i < end; ++i)
    if (grid[j][i]) kept.push_back(i);
  return kept;
}

TEST(RowShare, KeepsTheSamplesTheOwnershipRuleGives) {
  const char* const holes[] = {"tests/data/holes/catmark_hole_test1.obj", "tests/data/holes/catmark_hole_test2.obj"};
  std::vector<const char*> meshes(std::begin(kMeshes), std::end(kMeshes));
  meshes.insert(meshes.end(), std::begin(holes), std::end(holes));
  int hole_faces = 0;
  for (const char* mesh : meshes)
    for (const int depth : {1, 2, 3}) {
      SCOPED_TRACE(std::string(mesh) + " depth " + std::to_string(depth));
      const ControlMesh control = load_mesh(mesh);
      const Tessellator t(control, {depth, BoundaryMode::kEdgeAndCorner, true});
      const int n = t.lattice_size();
      const LatticeNumbering numbering(t.quad_mesh(), n);
      for (std::uint32_t f = 0; f < t.faces(); ++f) {
        hole_faces += t.quad_mesh().is_hole(f);
        const SampleGrid owned = owned_by_rule(t.quad_mesh(), f, n);
        for (int j = 0; j <= n; ++j) {
          // Spans of every length and start, as the tessellator's patches cut rows.
          for (int begin = 0; begin <= n; ++begin)
            for (int end = begin + 1; end <= n + 1; ++end)
              ASSERT_EQ(run_samples(numbering.owned_in_row(f, j), n, begin, end), marked(owned, j, begin, end))
                  << "face " << f << " row " << j << " [" << begin << ", " << end << ")";
          for (int i = 0; i <= n; ++i)
            ASSERT_EQ(numbering.owns(f, i, j), owned[j][i]) << "face " << f << " (" << i << ", " << j << ")";
          // What the vertex pass keeps of a face of the range: what it owns.
          ASSERT_EQ(run_samples(numbering.kept_in_row(f, 0, j), n, 0, n + 1), marked(owned, j, 0, n + 1))
              << "face " << f << " row " << j;
        }
      }
      for (ElementBits e = 0; e < 0xFF; ++e) {
        const SampleGrid on = samples_on(e, n);
        for (int j = 0; j <= n; ++j) {
          ASSERT_EQ(run_samples(LatticeNumbering::elements_in_row(e, n, j), n, 0, n + 1), marked(on, j, 0, n + 1))
              << "elements " << int(e) << " row " << j;
          // What it keeps of a face it imports from: the elements lent, whatever the face owns.
          if (e != 0) {
            ASSERT_EQ(run_samples(numbering.kept_in_row(0, e, j), n, 0, n + 1), marked(on, j, 0, n + 1))
                << "lent " << int(e) << " row " << j;
          }
        }
      }
    }
  EXPECT_GT(hole_faces, 0) << "the rule for holes is not exercised";
}

TEST(FaceIndices, ARowIsWhatIndexGivesSampleBySample) {
  for (const char* mesh : kMeshes)
    for (const int depth : {1, 2, 3, 4}) {
      SCOPED_TRACE(std::string(mesh) + " depth " + std::to_string(depth));
      const ControlMesh control = load_mesh(mesh);
      const Tessellator t(control, {depth, BoundaryMode::kEdgeAndCorner, true});
      const int n = t.lattice_size();
      const std::uint32_t faces = t.faces();
      // The whole mesh, and a part that imports from the faces before it.
      for (const FaceRange part : {FaceRange{0, faces}, FaceRange{faces / 2, faces}}) {
        const LatticeNumbering numbering(t.quad_mesh(), n, part);
        std::vector<std::uint64_t> row(n + 1);
        for (std::uint32_t f = part.first; f < part.last; ++f) {
          const LatticeNumbering::FaceIndices face(numbering, f);
          for (int j = 0; j <= n; ++j) {
            face.row(j, row.data());
            for (int i = 0; i <= n; ++i)
              ASSERT_EQ(row[i], face.index(i, j)) << "face " << f << " (" << i << ", " << j << ")";
          }
        }
      }
    }
}

// Every lattice size from 1 (a row of one quad, no inner sample) to past the depths' 2^d, on
// meshes with borders and holes, the whole mesh and a part that imports: the row formula
// (rows 0, 1, 2 and N looked up, the rest extrapolated) gives index() at every sample.
TEST(FaceIndices, EveryRowOfEveryLatticeSizeIsWhatIndexGives) {
  const char* const meshes[] = {"data/cube.obj", "data/open_grid.obj", "data/tri_ngon.obj",
                                "tests/data/holes/catmark_hole_test1.obj"};
  for (const char* mesh : meshes) {
    const ControlMesh control = load_mesh(mesh);
    const Tessellator t(control, {1, BoundaryMode::kEdgeAndCorner, true});
    const std::uint32_t faces = t.faces();
    for (const int n : {1, 2, 3, 4, 5, 7, 9}) {
      SCOPED_TRACE(std::string(mesh) + " size " + std::to_string(n));
      for (const FaceRange part : {FaceRange{0, faces}, FaceRange{faces / 3, faces}}) {
        const LatticeNumbering numbering(t.quad_mesh(), n, part);
        for (std::uint32_t f = part.first; f < part.last; ++f) {
          if (numbering.is_hole(f)) continue;
          const LatticeNumbering::FaceIndices face(numbering, f);
          for (int j = 0; j <= n; ++j) {
            const LatticeNumbering::IndexRow row = face.row(j);
            for (int i = 0; i <= n; ++i)
              ASSERT_EQ(row.at(i, n), face.index(i, j)) << "face " << f << " (" << i << ", " << j << ")";
          }
        }
      }
    }
  }
}

// A stream that keeps what it is given and holds extend() to the output's buffer, as the file
// does; once it has `limit` bytes, the next call stops the writer (throws Full), so that the
// first rows of a lattice too large to write can be checked.
class RecordingStream final : public ByteStream {
 public:
  struct Full : std::exception {};
  explicit RecordingStream(std::size_t limit) : limit_(limit) {}
  void write(const void* data, std::size_t bytes) override { std::memcpy(grow(bytes), data, bytes); }
  unsigned char* extend(std::size_t bytes) override {
    if (bytes > OutputFile::kBufferBytes) throw std::logic_error("extend past the buffer");
    ++extends;
    return grow(bytes);
  }
  std::vector<unsigned char> bytes;
  int extends = 0;

 private:
  unsigned char* grow(std::size_t size) {
    if (bytes.size() >= limit_) throw Full();
    bytes.resize(bytes.size() + size);
    return bytes.data() + bytes.size() - size;
  }
  std::size_t limit_;
};

// The vertex writer's one pass (records and bounds from one load of each vertex) against its
// two: the records encode_vertex_records gives and the bounds Bounds::add gives, for runs of
// every length, added to bounds that already hold earlier vertices.
TEST(BinaryVertexWriter, WritesTheRecordsAndBoundsOfItsPartsForEveryRunLength) {
  std::vector<FloatVertex> run;
  for (int k = 0; k < 23; ++k)
    run.push_back({{float(k % 7) - 3, 0.25f * k, -float(k * k)}, {0.6f, 0, 0.8f}, {float(k % 4), -float(k % 3)}});
  for (const bool uvs : {false, true})
    for (std::size_t count = 1; count <= run.size(); ++count) {
      const std::span<const FloatVertex> part = std::span<const FloatVertex>(run).first(count);
      RecordingStream stream(SIZE_MAX);
      BinaryVertexWriter writer(&stream, uvs);
      writer.bounds.add(std::span<const FloatVertex>(run).last(2));  // earlier vertices
      writer.vertices(part);
      std::vector<unsigned char> records(count * vertex_bytes(uvs));
      encode_vertex_records(part, uvs, records.data());
      Bounds expected;
      expected.add(std::span<const FloatVertex>(run).last(2));
      expected.add(part);
      EXPECT_EQ(stream.bytes, records) << count << " vertices" << (uvs ? " with uvs" : "");
      EXPECT_EQ(writer.bounds.min, expected.min) << count;
      EXPECT_EQ(writer.bounds.max, expected.max) << count;
      EXPECT_EQ(writer.bounds.uv_min, expected.uv_min) << count;
      EXPECT_EQ(writer.bounds.uv_max, expected.uv_max) << count;
    }
}

// A parallel vertex pass: each chunk's records and bounds encoded on a worker
// (encode_records), then handed to records() in order, gives the bytes and bounds of the one
// serial vertices() call, for every place the run is cut into two chunks. Bounds of chunks
// merge as one run's would: -0 and +0 compare equal, and the first one seen is kept.
TEST(BinaryVertexWriter, ChunksEncodedApartGiveTheRecordsAndBoundsOfOneRun) {
  std::vector<FloatVertex> run;
  for (int k = 0; k < 19; ++k) {
    const float zero = k % 2 ? -0.0f : 0.0f;  // signed zeros alternate at the minimum and maximum
    run.push_back({{zero, float(k % 5) * zero, 0.5f * k}, {0, 1, 0}, {zero, float(k % 3)}});
  }
  for (const bool uvs : {false, true})
    for (std::size_t cut = 1; cut < run.size(); ++cut) {
      const std::span<const FloatVertex> whole(run);
      RecordingStream serial_stream(SIZE_MAX), chunked_stream(SIZE_MAX);
      BinaryVertexWriter serial(&serial_stream, uvs), chunked(&chunked_stream, uvs);
      serial.vertices(whole);
      for (const std::span<const FloatVertex> chunk : {whole.first(cut), whole.subspan(cut)}) {
        std::vector<unsigned char> records(chunk.size() * chunked.record_bytes());
        Bounds bounds;
        chunked.encode_records(chunk, records.data(), bounds);
        chunked.records(bounds, records);
      }
      EXPECT_EQ(chunked_stream.bytes, serial_stream.bytes) << "cut at " << cut;
      for (int a = 0; a < 3; ++a) {
        EXPECT_EQ(std::signbit(chunked.bounds.min[a]), std::signbit(serial.bounds.min[a])) << cut << " axis " << a;
        EXPECT_EQ(std::signbit(chunked.bounds.max[a]), std::signbit(serial.bounds.max[a])) << cut << " axis " << a;
      }
      EXPECT_EQ(chunked.bounds.min, serial.bounds.min) << cut;
      EXPECT_EQ(chunked.bounds.max, serial.bounds.max) << cut;
      EXPECT_EQ(std::signbit(chunked.bounds.uv_min[0]), std::signbit(serial.bounds.uv_min[0])) << cut;
      EXPECT_EQ(chunked.bounds.uv_min, serial.bounds.uv_min) << cut;
      EXPECT_EQ(chunked.bounds.uv_max, serial.bounds.uv_max) << cut;
    }
}

// The low `size` bytes of v, little-endian.
void put_le(std::vector<unsigned char>& out, std::uint64_t v, int size) {
  for (int k = 0; k < size; ++k) out.push_back(static_cast<unsigned char>(v >> (8 * k)));
}

// Calls quad(a, b, c, d) for the quads of face f's rows [0, rows), from FaceIndices::index
// sample by sample.
template <class Quad>
void for_quads_of_rows(const LatticeNumbering& numbering, std::uint32_t f, int rows, Quad&& quad) {
  const LatticeNumbering::FaceIndices face(numbering, f);
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < numbering.size(); ++i)
      quad(face.index(i, j), face.index(i + 1, j), face.index(i + 1, j + 1), face.index(i, j + 1));
}

// A lattice whose rows are longer than the output's buffer in every encoding (12 to 26 bytes a
// quad), which no supported depth makes: the numbering alone, with no samples.
constexpr int kLongRow = 100'000;
static_assert(kLongRow * std::size_t{12} > OutputFile::kBufferBytes);

TEST(TriangleIndices, ARowLongerThanTheBufferIsWrittenWhole) {
  const ControlMesh control = load_mesh("data/cube.obj");
  const Tessellator t(control, {1, BoundaryMode::kEdgeAndCorner, true});
  const LatticeNumbering numbering(t.quad_mesh(), kLongRow);
  constexpr int kRows = 2;
  for (const int index_bytes : {2, 4}) {
    std::vector<unsigned char> expected;
    for_quads_of_rows(numbering, 0, kRows, [&](std::uint64_t a, std::uint64_t b, std::uint64_t c, std::uint64_t d) {
      for (const std::uint64_t v : {a, b, c, a, c, d}) put_le(expected, v, index_bytes);
    });
    for (const int threads : {1, 2}) {
      SCOPED_TRACE(std::to_string(index_bytes) + "-byte indices, " + std::to_string(threads) + " threads");
      RecordingStream out(expected.size());
      EXPECT_THROW(write_triangle_indices(numbering, index_bytes, out, nullptr, threads), RecordingStream::Full);
      EXPECT_TRUE(out.bytes == expected);
      if (threads == 1) {
        EXPECT_GT(out.extends, kRows) << "a row in one piece";
      }
    }
  }
}

TEST(PlyFaces, ARowLongerThanTheBufferIsWrittenWhole) {
  const ControlMesh control = load_mesh("data/cube.obj");
  const Tessellator t(control, {1, BoundaryMode::kEdgeAndCorner, true});
  const LatticeNumbering numbering(t.quad_mesh(), kLongRow);
  constexpr int kRows = 2;
  for (const bool triangles : {false, true}) {
    SCOPED_TRACE(triangles ? "triangles" : "quads");
    std::vector<unsigned char> expected;
    const auto face = [&](std::initializer_list<std::uint64_t> corners) {
      expected.push_back(static_cast<unsigned char>(corners.size()));
      for (const std::uint64_t v : corners) put_le(expected, v, 4);
    };
    for_quads_of_rows(numbering, 0, kRows, [&](std::uint64_t a, std::uint64_t b, std::uint64_t c, std::uint64_t d) {
      if (triangles) {
        face({a, b, c});
        face({a, c, d});
      } else {
        face({a, b, c, d});
      }
    });
    for (const int threads : {1, 2}) {
      SCOPED_TRACE(std::to_string(threads) + " threads");
      RecordingStream out(expected.size());
      EXPECT_THROW(write_ply_faces(numbering, triangles, out, nullptr, threads), RecordingStream::Full);
      EXPECT_TRUE(out.bytes == expected);
      if (threads == 1) {
        EXPECT_GT(out.extends, kRows) << "a row in one piece";
      }
    }
  }
}

// The face lists and triangle indices of whole lattices of every size from 1 to past the
// vector groups of the encoders (a run of 0, 1, 2, 3, 4, 5 ... quads between a row's ends), on
// every thread count: the bytes index() gives sample by sample.
TEST(IndexPass, EveryLatticeSizeGivesTheBytesOfIndexSampleBySample) {
  const char* const meshes[] = {"data/open_grid.obj", "tests/data/holes/catmark_hole_test1.obj"};
  for (const char* mesh : meshes) {
    const ControlMesh control = load_mesh(mesh);
    const Tessellator t(control, {1, BoundaryMode::kEdgeAndCorner, true});
    for (const int n : {1, 2, 3, 4, 5, 6, 7, 8, 11}) {
      const LatticeNumbering numbering(t.quad_mesh(), n);
      // Format 0, 1: PLY quads, triangles; 2, 4: 16- and 32-bit triangle indices.
      for (const int format : {0, 1, 2, 4}) {
        std::vector<unsigned char> expected;
        const auto face = [&](std::initializer_list<std::uint64_t> corners) {
          expected.push_back(static_cast<unsigned char>(corners.size()));
          for (const std::uint64_t v : corners) put_le(expected, v, 4);
        };
        for (std::uint32_t f = 0; f < t.faces(); ++f) {
          if (numbering.is_hole(f)) continue;
          for_quads_of_rows(numbering, f, n, [&](std::uint64_t a, std::uint64_t b, std::uint64_t c, std::uint64_t d) {
            if (format == 0) {
              face({a, b, c, d});
            } else if (format == 1) {
              face({a, b, c});
              face({a, c, d});
            } else {
              for (const std::uint64_t v : {a, b, c, a, c, d}) put_le(expected, v, format);
            }
          });
        }
        for (const int threads : {1, 2}) {
          SCOPED_TRACE(std::string(mesh) + " size " + std::to_string(n) + " format " + std::to_string(format) +
                       ", " + std::to_string(threads) + " threads");
          RecordingStream out(expected.size() + 1);
          if (format < 2)
            write_ply_faces(numbering, format == 1, out, nullptr, threads);
          else
            write_triangle_indices(numbering, format, out, nullptr, threads);
          EXPECT_TRUE(out.bytes == expected);
        }
      }
    }
  }
}

std::string temp_path(const char* name) {
  return ::testing::TempDir() + "fdtess_parts_" + std::to_string(::getpid()) + "_" + name;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

TEST(OutputFile, BytesExtendedInPlaceAndWrittenComeInTheirOrder) {
  const std::string path = temp_path("extend.bin");
  std::string expected;
  {
    OutputFile out(path);
    for (int round = 0; round < 40; ++round) {
      // Enough rounds to pass the buffer several times, extends and writes interleaved.
      const std::size_t size = 1000 + 97'000 * static_cast<std::size_t>(round % 3);
      unsigned char* p = out.extend(size);
      for (std::size_t k = 0; k < size; ++k) p[k] = static_cast<unsigned char>(k * 7 + round);
      for (std::size_t k = 0; k < size; ++k) expected.push_back(static_cast<char>(k * 7 + round));
      const std::string text = "round " + std::to_string(round);
      out.write(text);
      expected += text;
      EXPECT_EQ(out.size(), expected.size());
    }
    EXPECT_THROW(out.extend(OutputFile::kBufferBytes + 1), std::logic_error);
    out.commit();
  }
  EXPECT_EQ(read_file(path), expected);
  std::remove(path.c_str());
}

TEST(OutputFile, AskForAPipeAsLargeAsItsBuffer) {
  const std::string fifo = temp_path("fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // The reader end first, non-blocking, so that opening the writer end does not wait.
  const int reader = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
  ASSERT_GE(reader, 0);
  const int before = ::fcntl(reader, F_GETPIPE_SZ);
  {
    OutputFile out(fifo);
    out.write(std::string_view("ply\n"));
    out.commit();
  }
  const int after = ::fcntl(reader, F_GETPIPE_SZ);
  char text[8] = {};
  EXPECT_EQ(::read(reader, text, sizeof text), 4);
  EXPECT_STREQ(text, "ply\n");
  ::close(reader);
  std::remove(fifo.c_str());
  std::ifstream max_size("/proc/sys/fs/pipe-max-size");
  std::size_t allowed = 0;
  max_size >> allowed;
  EXPECT_LT(before, static_cast<int>(OutputFile::kPipeBytes)) << "the default pipe is smaller";
  // Without the privilege to pass the system's limit, a limit below the size leaves the pipe.
  const bool may = allowed >= OutputFile::kPipeBytes || ::geteuid() == 0;
  EXPECT_EQ(after, may ? static_cast<int>(OutputFile::kPipeBytes) : before);
}

TEST(Base64Stream, EncodesExtendedBytesAsIfTheyWereWritten) {
  const std::string a = temp_path("a.txt"), b = temp_path("b.txt");
  const std::string data = "any carnal pleasure.\x01\xff\x7f";
  {
    OutputFile out(a);
    Base64Stream stream(out);
    stream.write(data.data(), data.size());
    stream.finish();
    out.commit();
  }
  {
    OutputFile out(b);
    Base64Stream stream(out);
    std::memcpy(stream.extend(5), data.data(), 5);
    stream.write(data.data() + 5, 3);
    std::memcpy(stream.extend(data.size() - 8), data.data() + 8, data.size() - 8);
    // The limit of every ByteStream, as OutputFile::extend has it.
    EXPECT_THROW(stream.extend(OutputFile::kBufferBytes + 1), std::logic_error);
    stream.finish();
    out.commit();
  }
  EXPECT_EQ(read_file(a), "YW55IGNhcm5hbCBwbGVhc3VyZS4B/38=");
  EXPECT_EQ(read_file(b), read_file(a));
  std::remove(a.c_str());
  std::remove(b.c_str());
}

// RFC 4648's base64, six bits at a time, as the definition reads.
std::string base64_by_definition(const std::string& data) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string text;
  const std::size_t bits = 8 * data.size();
  for (std::size_t at = 0; at < bits; at += 6) {
    int v = 0;
    for (std::size_t b = at; b < at + 6; ++b)
      v = 2 * v + (b < bits ? (static_cast<unsigned char>(data[b / 8]) >> (7 - b % 8)) & 1 : 0);
    text += kAlphabet[v];
  }
  while (text.size() % 4) text += '=';
  return text;
}

TEST(Base64Stream, IsRfc4648ForAnyBytesInAnyPieces) {
  // Pieces of every length mod 3, written and extended, and one write past the output buffer
  // (OutputFile::kBufferBytes), which the stream encodes in several pieces.
  std::mt19937 rng(4648);
  const std::string path = temp_path("b64.txt");
  for (const std::size_t length : {std::size_t{0}, std::size_t{1}, std::size_t{2}, std::size_t{3}, std::size_t{1000},
                                   std::size_t{3} * OutputFile::kBufferBytes / 2 + 1}) {
    std::string data(length, '\0');
    for (char& c : data) c = static_cast<char>(rng());
    {
      OutputFile out(path);
      Base64Stream stream(out);
      std::size_t at = 0;
      while (at < length) {
        const std::size_t piece = std::min<std::size_t>(length - at, rng() % 2 ? rng() % 8 : length);
        if (rng() % 2 && piece <= OutputFile::kBufferBytes)
          std::memcpy(stream.extend(piece), data.data() + at, piece);
        else
          stream.write(data.data() + at, piece);
        at += piece;
      }
      stream.finish();
      out.commit();
    }
    EXPECT_EQ(read_file(path), base64_by_definition(data)) << length << " bytes";
  }
  std::remove(path.c_str());
}

}  // namespace
}  // namespace fdtess
