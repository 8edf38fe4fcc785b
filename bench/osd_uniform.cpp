// osd_uniform: the memory a conventional Catmull-Clark tessellation needs, for comparison with
// fdtess. Reads an OBJ, refines it uniformly to level DEPTH with OpenSubdiv Far (TopologyRefiner
// + PrimvarRefiner::Interpolate level by level, then PrimvarRefiner::Limit for limit positions
// and tangents on the last level) and prints one JSON line on standard output: the last level's
// vertex and face counts, the seconds taken and the process's peak RSS (getrusage ru_maxrss).
//
//     osd_uniform MESH.obj DEPTH [--max-rss-gib G]
//     osd_uniform --version          the OpenSubdiv version it was built with
//
// The whole refined mesh lives in memory, and it grows 4x per level; a run whose estimated RSS
// (kBytesPerVertex per last-level vertex) is over G GiB (default kDefaultMaxRssGib) is not
// attempted: it prints {"skipped":true,...} with the estimate and exits 0.
//
// Only what the comparison needs is read: `v` lines and `f` lines (indices v, v/vt, v//vn or
// v/vt/vn, 1-based or negative); everything else is ignored. The mesh is refined as smooth
// Catmull-Clark with edge-and-corner boundaries, fdtess's default.
#include <sys/resource.h>

#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>
#include <opensubdiv/version.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using namespace OpenSubdiv;

// RSS per last-level vertex, to decide whether to run at all: this program measured ~330 bytes
// at levels 2..3 of the 200k-face cube-sphere (bench/make_mesh.py) and at level 8 of
// data/spot.obj; 380 leaves a margin, so that a run that is attempted stays under the cap.
constexpr double kBytesPerVertex = 380;
// A run above this is not attempted: the machines this runs on have 24 GiB, shared.
constexpr double kDefaultMaxRssGib = 8;
// Far::TopologyRefiner::UniformOptions stores the level in 4 bits.
constexpr int kMaxOsdLevel = 15;

// A primvar as PrimvarRefiner wants it: Clear() and AddWithWeight().
struct Point3 {
  float p[3];
  void Clear() { p[0] = p[1] = p[2] = 0; }
  void AddWithWeight(const Point3& src, float w) {
    p[0] += w * src.p[0];
    p[1] += w * src.p[1];
    p[2] += w * src.p[2];
  }
};

struct ObjMesh {
  std::vector<Point3> positions;
  std::vector<int> face_sizes;
  std::vector<int> face_vertices;  // 0-based
};

// Parses one `f` corner ("7", "7/2", "7//3", "-1/2/3") into a 0-based vertex index.
int corner_index(const std::string& token, std::size_t vertices, const std::string& where) {
  const long value = std::strtol(token.c_str(), nullptr, 10);
  const long index = value < 0 ? static_cast<long>(vertices) + value : value - 1;
  if (value == 0 || index < 0 || index >= static_cast<long>(vertices))
    throw std::runtime_error(where + ": bad vertex index '" + token + "'");
  return static_cast<int>(index);
}

ObjMesh read_obj(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open: " + path);
  ObjMesh mesh;
  std::string line, keyword, token;
  for (int number = 1; std::getline(in, line); ++number) {
    std::istringstream fields(line);
    if (!(fields >> keyword)) continue;
    const std::string where = path + ":" + std::to_string(number);
    if (keyword == "v") {
      Point3 v{};
      if (!(fields >> v.p[0] >> v.p[1] >> v.p[2]))
        throw std::runtime_error(where + ": bad vertex");
      mesh.positions.push_back(v);
    } else if (keyword == "f") {
      int size = 0;
      for (; fields >> token; ++size)
        mesh.face_vertices.push_back(corner_index(token, mesh.positions.size(), where));
      if (size < 3) throw std::runtime_error(where + ": a face needs 3 or more corners");
      mesh.face_sizes.push_back(size);
    }
  }
  if (mesh.face_sizes.empty()) throw std::runtime_error(path + ": no faces");
  return mesh;
}

std::unique_ptr<Far::TopologyRefiner> make_refiner(const ObjMesh& mesh) {
  Far::TopologyDescriptor desc;
  desc.numVertices = static_cast<int>(mesh.positions.size());
  desc.numFaces = static_cast<int>(mesh.face_sizes.size());
  desc.numVertsPerFace = mesh.face_sizes.data();
  desc.vertIndicesPerFace = mesh.face_vertices.data();
  Sdc::Options sdc;
  sdc.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER);
  using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
  std::unique_ptr<Far::TopologyRefiner> refiner(
      Factory::Create(desc, Factory::Options(Sdc::SCHEME_CATMARK, sdc)));
  if (!refiner) throw std::runtime_error("OpenSubdiv could not build the topology");
  return refiner;
}

// Last-level vertices of a closed mesh: after one level every face is a quad, one per corner of
// the control mesh, and each further level makes 4 of each; a closed quad mesh has about as
// many vertices as faces (Euler).
double estimated_vertices(const ObjMesh& mesh, int depth) {
  if (depth == 0) return static_cast<double>(mesh.positions.size());
  return static_cast<double>(mesh.face_vertices.size()) * std::pow(4.0, depth - 1);
}

std::uint64_t peak_rss_bytes() {
  struct rusage usage {};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<std::uint64_t>(usage.ru_maxrss) * 1024;  // Linux reports KiB
}

struct Args {
  std::string mesh;
  int depth = 0;
  double max_rss_gib = kDefaultMaxRssGib;
};

Args parse_args(int argc, char** argv) {
  Args args;
  if (argc == 2 && std::string(argv[1]) == "--version") {
    std::printf("%d.%d.%d\n", OPENSUBDIV_VERSION_MAJOR, OPENSUBDIV_VERSION_MINOR,
                OPENSUBDIV_VERSION_PATCH);
    std::exit(0);
  }
  std::vector<std::string> positional;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--max-rss-gib" && i + 1 < argc)
      args.max_rss_gib = std::atof(argv[++i]);
    else
      positional.push_back(a);
  }
  if (positional.size() != 2)
    throw std::invalid_argument("usage: osd_uniform MESH.obj DEPTH [--max-rss-gib G]");
  args.mesh = positional[0];
  args.depth = std::atoi(positional[1].c_str());
  const bool digits = positional[1].find_first_not_of("0123456789") == std::string::npos;
  if (!digits || args.depth < 0 || args.depth > kMaxOsdLevel)
    throw std::invalid_argument("DEPTH must be 0.." + std::to_string(kMaxOsdLevel));
  return args;
}

// Refines to args.depth and takes the limit; returns a checksum so that nothing is optimized out.
double refine_and_limit(Far::TopologyRefiner& refiner, const ObjMesh& mesh, int depth) {
  Far::TopologyRefiner::UniformOptions uniform(depth);
  uniform.fullTopologyInLastLevel = true;  // Limit() needs the last level's vertex rings
  refiner.RefineUniform(uniform);

  // Two levels at a time: the one interpolated from and the one interpolated to.
  Far::PrimvarRefiner primvar(refiner);
  std::vector<Point3> src = mesh.positions, dst;
  for (int level = 1; level <= depth; ++level) {
    dst.assign(refiner.GetLevel(level).GetNumVertices(), Point3{});
    Point3* out = dst.data();
    primvar.Interpolate(level, src.data(), out);
    src.swap(dst);
  }
  dst.clear();
  dst.shrink_to_fit();

  const std::size_t n = src.size();
  std::vector<Point3> pos(n), du(n), dv(n);
  Point3 *pos_out = pos.data(), *du_out = du.data(), *dv_out = dv.data();
  primvar.Limit(src.data(), pos_out, du_out, dv_out);
  double sum = 0;
  for (std::size_t i = 0; i < n; ++i) sum += pos[i].p[0] + du[i].p[1] + dv[i].p[2];
  return sum;
}

int run(const Args& args) {
  const auto start = std::chrono::steady_clock::now();
  const ObjMesh mesh = read_obj(args.mesh);
  const double estimate = estimated_vertices(mesh, args.depth) * kBytesPerVertex;
  if (estimate > args.max_rss_gib * 1024 * 1024 * 1024) {
    std::printf("{\"depth\":%d,\"skipped\":true,\"estimated_rss_bytes\":%.0f,\"max_rss_gib\":%g}\n",
                args.depth, estimate, args.max_rss_gib);
    return 0;
  }
  std::unique_ptr<Far::TopologyRefiner> refiner = make_refiner(mesh);
  const std::uint64_t base_rss = peak_rss_bytes();
  const double checksum = refine_and_limit(*refiner, mesh, args.depth);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const Far::TopologyLevel& last = refiner->GetLevel(args.depth);
  std::printf("{\"depth\":%d,\"vertices\":%d,\"faces\":%d,\"seconds\":%.3f,"
              "\"base_rss_bytes\":%llu,\"peak_rss_bytes\":%llu,\"estimated_rss_bytes\":%.0f,"
              "\"checksum\":%.6g}\n",
              args.depth, last.GetNumVertices(), last.GetNumFaces(), seconds,
              static_cast<unsigned long long>(base_rss),
              static_cast<unsigned long long>(peak_rss_bytes()), estimate, checksum);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(parse_args(argc, argv));
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "Error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "Error: %s\n", e.what());
    return 1;
  }
}
