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
#include <string>
#include <vector>

#include "out/binary_stream.h"
#include "out/lattice_numbering.h"
#include "out/output_file.h"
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
        // A sub-range, so that the offsets are exercised.
        const int k0 = 3, k1 = s.count - 2;
        std::vector<FloatVertex> fast(k1 - k0);
        float_vertices(s, k0, k1, origin, fast.data());
        for (int k = k0; k < k1; ++k)
          EXPECT_TRUE(same_bits(fast[k - k0], float_vertex(s, k, origin))) << "sample " << k;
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

TEST(RowShare, KeepsTheSamplesThatOwnsAndOnElementsKeep) {
  for (const char* mesh : kMeshes)
    for (const int depth : {1, 2, 3}) {
      SCOPED_TRACE(std::string(mesh) + " depth " + std::to_string(depth));
      const ControlMesh control = load_mesh(mesh);
      const Tessellator t(control, {depth, BoundaryMode::kEdgeAndCorner, true});
      const int n = t.lattice_size();
      const LatticeNumbering numbering(t.quad_mesh(), n);
      // Spans of every length and start, as the tessellator's patches cut rows.
      for (std::uint32_t f = 0; f < t.faces(); ++f)
        for (int j = 0; j <= n; ++j)
          for (int begin = 0; begin <= n; ++begin)
            for (int end = begin + 1; end <= n + 1; ++end) {
              std::vector<int> owned;
              for (int i = begin; i < end; ++i)
                if (numbering.owns(f, i, j)) owned.push_back(i);
              ASSERT_EQ(run_samples(numbering.owned_in_row(f, j), n, begin, end), owned)
                  << "face " << f << " row " << j << " [" << begin << ", " << end << ")";
            }
      for (ElementBits e = 0; e < 0xFF; ++e)
        for (int j = 0; j <= n; ++j) {
          std::vector<int> on;
          for (int i = 0; i <= n; ++i)
            if (LatticeNumbering::on_elements(e, n, i, j)) on.push_back(i);
          ASSERT_EQ(run_samples(LatticeNumbering::elements_in_row(e, n, j), n, 0, n + 1), on)
              << "elements " << int(e) << " row " << j;
        }
    }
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
  EXPECT_LT(before, static_cast<int>(OutputFile::kBufferBytes)) << "the default pipe is smaller";
  // Without the privilege to pass the system's limit, a limit below the buffer leaves the pipe.
  const bool may = allowed >= OutputFile::kBufferBytes || ::geteuid() == 0;
  EXPECT_EQ(after, may ? static_cast<int>(OutputFile::kBufferBytes) : before);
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
    stream.finish();
    out.commit();
  }
  EXPECT_EQ(read_file(a), "YW55IGNhcm5hbCBwbGVhc3VyZS4B/38=");
  EXPECT_EQ(read_file(b), read_file(a));
  std::remove(a.c_str());
  std::remove(b.c_str());
}

}  // namespace
}  // namespace fdtess
