// bench/tessellate: the tessellator alone against OpenSubdiv, in one binary and one run, so the
// ratios compare methods measured side by side on the same machine state.
//
//     tessellate [Google Benchmark flags]                 samples/s of every method
//     FDTESS_BENCH_MESH=FILE tessellate [flags]           and of fdtess and Bfr on FILE
//     tessellate --instructions METHOD MESH DEPTH         one pass, for callgrind
//
// Methods, each producing limit positions and unit normals from exact first derivatives:
//   Fdtess     fdtess::Tessellator, one thread, into a sink that discards the spans.
//   Bfr        Bfr::RefinerSurfaceFactory + Bfr::Surface<float> + Bfr::Tessellation, uniform
//              rate 2^depth per face edge, Surface::Evaluate(uv, P, Du, Dv) at every coordinate,
//              normal = normalize(Du x Dv); approximation levels = depth, so every sample is on
//              the limit surface. The factory (and its cache of irregular patches) lives across
//              iterations, as an application would keep it.
//   FarFull    Far: TopologyRefinerFactory::Create + RefineUniform(depth) + PrimvarRefiner
//              Interpolate level by level + Limit(positions, both tangents), normals from the
//              tangents: everything a uniform-refinement tessellation does per run.
//   FarPrimvar the same with the topology refined once, outside the timed loop (Interpolate +
//              Limit + normals only): OpenSubdiv's best case, for a mesh whose topology is reused.
//   Cgal       CGAL::Subdivision_method_3::CatmullClark_subdivision on a copy of a Surface_mesh,
//              depth iterations: refined control points only (no limit positions, no normals),
//              one sample per output vertex. The copy is timed, as the method refines in place.
//
// Meshes, generated here so the binary needs no files:
//   torus  32 x 16 quads, every vertex of valence 4: every patch regular.
//   mixed  a cube-sphere of 6 x 9 x 9 quads (bench/make_mesh.py --grid 9) with 54 of its quads
//          split into two triangles: 432 quads + 108 triangles, 8 vertices of valence 3 and 108
//          of valence 5; fdtess and OpenSubdiv both take one global Catmull-Clark step first.
// With --instructions, MESH may also be a file (.obj, .gltf, .glb), read as fdtess reads it:
// a triangle mesh, for one, where every face after the global step has two extraordinary
// corners.
//
// Counting (counters items_per_second and vertices_per_second):
//   samples   limit samples as each method produces them: fdtess (2^d' + 1)^2 per face of its
//             quad mesh (face borders included, so a shared sample counts once per face that
//             evaluates it), Bfr Tessellation::GetNumCoords() per face (the same for quads; a
//             triangle's 3 quad sub-faces share their seams), Far one per level-d vertex.
//   vertices  the distinct lattice points, the level-d vertex count: the same for every method,
//             so vertices_per_second compares equal work.
#include <benchmark/benchmark.h>
#include <valgrind/callgrind.h>

#include <opensubdiv/bfr/refinerSurfaceFactory.h>
#include <opensubdiv/bfr/surface.h>
#include <opensubdiv/bfr/tessellation.h>
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/subdivision_method_3.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "io/read_input.h"
#include "mesh/control_mesh.h"
#include "tess/tessellator.h"

namespace {

using namespace OpenSubdiv;

// Far's uniform refinement keeps every level in memory; bench/osd_uniform measured ~330 bytes
// of RSS per last-level vertex, so 380 is a safe estimate. Runs above the cap are skipped: the
// machine has 24 GiB, shared.
constexpr double kFarBytesPerVertex = 380;
constexpr double kFarMaxBytes = 4.0 * (1ull << 30);
// CGAL's Surface_mesh at the last level, and the level before it while refining: ~200 bytes a
// vertex (a point, 4 halfedges of 4 indices, a face, the property maps), under the same cap.
constexpr double kCgalBytesPerVertex = 200;
// Samples are kept alive in blocks of this many, as fdtess's own span buffer does.
constexpr int kBlock = 256;

// ---- meshes ----

fdtess::PolygonSoup torus_soup(int around, int across) {
  fdtess::PolygonSoup soup;
  soup.source = "torus";
  const double kPi = std::acos(-1.0), big = 1.0, small = 0.4;
  for (int i = 0; i < around; ++i)
    for (int j = 0; j < across; ++j) {
      const double a = 2 * kPi * i / around, b = 2 * kPi * j / across;
      const double r = big + small * std::cos(b);
      soup.positions.push_back({r * std::cos(a), r * std::sin(a), small * std::sin(b)});
    }
  auto index = [&](int i, int j) { return static_cast<std::uint32_t>((i % around) * across + j % across); };
  for (int i = 0; i < around; ++i)
    for (int j = 0; j < across; ++j) {
      for (auto v : {index(i, j), index(i + 1, j), index(i + 1, j + 1), index(i, j + 1)})
        soup.face_vertices.push_back(v);
      soup.face_offsets.push_back(static_cast<std::uint32_t>(soup.face_vertices.size()));
    }
  return soup;
}

// bench/make_mesh.py's cube-sphere with grid n, with the quads at (u, v) = 1 mod 3 split along a
// diagonal (alternating diagonals), which makes those diagonals' ends valence 5.
fdtess::PolygonSoup mixed_soup(int n) {
  fdtess::PolygonSoup soup;
  soup.source = "mixed";
  std::map<std::tuple<int, int, int>, std::uint32_t> index;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j)
      for (int k = 0; k <= n; ++k) {
        if (0 < i && i < n && 0 < j && j < n && 0 < k && k < n) continue;
        index[{i, j, k}] = static_cast<std::uint32_t>(soup.positions.size());
        const double x = 2.0 * i / n - 1, y = 2.0 * j / n - 1, z = 2.0 * k / n - 1;
        const double r = std::sqrt(x * x + y * y + z * z);
        soup.positions.push_back({x / r, y / r, z / r});
      }
  auto add_face = [&](std::initializer_list<std::uint32_t> corners) {
    for (auto c : corners) soup.face_vertices.push_back(c);
    soup.face_offsets.push_back(static_cast<std::uint32_t>(soup.face_vertices.size()));
  };
  int split = 0;
  for (int axis = 0; axis < 3; ++axis) {
    const int b = (axis + 1) % 3, c = (axis + 2) % 3;
    for (int level : {0, n}) {
      const int u_axis = level == n ? b : c, v_axis = level == n ? c : b;
      for (int u = 0; u < n; ++u)
        for (int v = 0; v < n; ++v) {
          std::uint32_t q[4];
          const int du[4] = {0, 1, 1, 0}, dv[4] = {0, 0, 1, 1};
          for (int k = 0; k < 4; ++k) {
            int p[3];
            p[axis] = level;
            p[u_axis] = u + du[k];
            p[v_axis] = v + dv[k];
            q[k] = index.at({p[0], p[1], p[2]});
          }
          if (u % 3 == 1 && v % 3 == 1) {
            if (split++ % 2) {
              add_face({q[0], q[1], q[2]});
              add_face({q[0], q[2], q[3]});
            } else {
              add_face({q[0], q[1], q[3]});
              add_face({q[1], q[2], q[3]});
            }
          } else {
            add_face({q[0], q[1], q[2], q[3]});
          }
        }
    }
  }
  return soup;
}

const fdtess::PolygonSoup& soup_for(const std::string& name) {
  static const fdtess::PolygonSoup torus = torus_soup(32, 16), mixed = mixed_soup(9);
  static std::map<std::string, fdtess::PolygonSoup> files;
  if (name == "torus") return torus;
  if (name == "mixed") return mixed;
  if (name.find('.') != std::string::npos) {
    auto it = files.find(name);
    if (it == files.end()) {
      fdtess::PolygonSoup soup = fdtess::read_input(name, fdtess::ReadOptions{});
      soup.uvs.clear();  // positions and normals only, as every method here gives
      soup.corner_uv.clear();
      it = files.emplace(name, std::move(soup)).first;
    }
    return it->second;
  }
  throw std::invalid_argument("unknown mesh " + name + " (torus, mixed, or a file)");
}

// ---- OpenSubdiv's view of a soup ----

struct Point3 {
  float p[3];
  void Clear() { p[0] = p[1] = p[2] = 0; }
  void AddWithWeight(const Point3& src, float w) {
    p[0] += w * src.p[0];
    p[1] += w * src.p[1];
    p[2] += w * src.p[2];
  }
};

struct OsdMesh {
  std::vector<int> face_sizes, face_vertices;
  std::vector<Point3> points;
  std::vector<float> flat;  // points as x, y, z, ... for Bfr
};

OsdMesh osd_mesh(const fdtess::PolygonSoup& soup) {
  OsdMesh m;
  for (std::size_t f = 0; f < soup.faces(); ++f) m.face_sizes.push_back(static_cast<int>(soup.face_size(f)));
  m.face_vertices.assign(soup.face_vertices.begin(), soup.face_vertices.end());
  for (const auto& p : soup.positions) {
    m.points.push_back({{float(p[0]), float(p[1]), float(p[2])}});
    for (double c : p) m.flat.push_back(float(c));
  }
  return m;
}

std::unique_ptr<Far::TopologyRefiner> make_refiner(const OsdMesh& m) {
  Far::TopologyDescriptor desc;
  desc.numVertices = static_cast<int>(m.points.size());
  desc.numFaces = static_cast<int>(m.face_sizes.size());
  desc.numVertsPerFace = m.face_sizes.data();
  desc.vertIndicesPerFace = m.face_vertices.data();
  Sdc::Options sdc;
  sdc.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER);
  using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
  std::unique_ptr<Far::TopologyRefiner> refiner(Factory::Create(desc, Factory::Options(Sdc::SCHEME_CATMARK, sdc)));
  if (!refiner) throw std::runtime_error("OpenSubdiv could not build the topology");
  return refiner;
}

// Level-d vertex count of the soup's mesh: V + E + F at level 1, then each level of an all-quad
// mesh adds E + F again (V' = V + E + F, E' = 2E + 4F, F' = 4F).
double lattice_vertices(const fdtess::PolygonSoup& soup, int depth) {
  double v = 0, e = 0, f = 0;
  {
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
    std::vector<bool> used(soup.positions.size());
    for (std::size_t face = 0; face < soup.faces(); ++face) {
      const std::size_t n = soup.face_size(face), o = soup.face_offsets[face];
      for (std::size_t k = 0; k < n; ++k) {
        auto a = soup.face_vertices[o + k], b = soup.face_vertices[o + (k + 1) % n];
        used[a] = true;
        edges[{std::min(a, b), std::max(a, b)}] = 1;
      }
    }
    for (bool u : used) v += u;
    e = static_cast<double>(edges.size());
    f = static_cast<double>(soup.faces());
    if (depth == 0) return v;
    // Level 1: every n-gon becomes n quads.
    const double v1 = v + e + f, e1 = 2 * e + static_cast<double>(soup.face_vertices.size()),
                 f1 = static_cast<double>(soup.face_vertices.size());
    v = v1, e = e1, f = f1;
  }
  for (int level = 2; level <= depth; ++level) {
    const double v1 = v + e + f, e1 = 2 * e + 4 * f, f1 = 4 * f;
    v = v1, e = e1, f = f1;
  }
  return v;
}

inline void normal_of(const float du[3], const float dv[3], float n[3]) {
  const float x = du[1] * dv[2] - du[2] * dv[1], y = du[2] * dv[0] - du[0] * dv[2], z = du[0] * dv[1] - du[1] * dv[0];
  const float len = std::sqrt(x * x + y * y + z * z);
  const float inv = len > 0 ? 1 / len : 0;
  n[0] = x * inv, n[1] = y * inv, n[2] = z * inv;
}

// ---- the methods: set up once, then pass() evaluates the whole surface and returns samples ----

// Counts samples and lets the compiler assume every value is read; keeps nothing.
class DiscardSink final : public fdtess::SampleSink {
 public:
  void samples(const fdtess::SampleSpan& span) override {
    benchmark::DoNotOptimize(span.positions);
    benchmark::DoNotOptimize(span.normals);
    benchmark::ClobberMemory();
    count += static_cast<std::uint64_t>(span.count);
  }
  std::uint64_t count = 0;
};

class Method {
 public:
  virtual ~Method() = default;
  virtual std::uint64_t pass() = 0;
};

class FdtessMethod final : public Method {
 public:
  FdtessMethod(const fdtess::PolygonSoup& soup, int depth)
      : control_(fdtess::build_control_mesh(soup)),
        tess_(control_, {depth, fdtess::BoundaryMode::kEdgeAndCorner, true, 1}) {}
  std::uint64_t pass() override {
    DiscardSink sink;
    tess_.run(sink);
    return sink.count;
  }

 private:
  fdtess::ControlMesh control_;
  fdtess::Tessellator tess_;
};

class BfrMethod final : public Method {
 public:
  BfrMethod(const fdtess::PolygonSoup& soup, int depth) : mesh_(osd_mesh(soup)), refiner_(make_refiner(mesh_)), rate_(1 << depth) {
    Bfr::SurfaceFactory::Options options;
    options.SetApproxLevelSmooth(depth).SetApproxLevelSharp(depth);
    factory_ = std::make_unique<Bfr::RefinerSurfaceFactory<>>(*refiner_, options);
  }
  std::uint64_t pass() override {
    std::uint64_t samples = 0;
    Bfr::Surface<float> surface;
    const Bfr::Surface<float>::PointDescriptor desc(3);
    for (int face = 0; face < factory_->GetNumFaces(); ++face) {
      if (!factory_->InitVertexSurface(face, &surface)) continue;
      const Bfr::Tessellation pattern(surface.GetParameterization(), rate_);
      const int n = pattern.GetNumCoords();
      coords_.resize(2 * static_cast<std::size_t>(n));
      pattern.GetCoords(coords_.data());
      patch_.resize(3 * static_cast<std::size_t>(surface.GetNumPatchPoints()));
      surface.PreparePatchPoints(mesh_.flat.data(), desc, patch_.data(), desc);
      for (int k = 0; k < n; ++k) {
        const int b = k % kBlock;
        float du[3], dv[3];
        surface.Evaluate(&coords_[2 * k], patch_.data(), desc, pos_[b], du, dv);
        normal_of(du, dv, nrm_[b]);
        if (b == kBlock - 1 || k == n - 1) {
          benchmark::DoNotOptimize(pos_);
          benchmark::DoNotOptimize(nrm_);
          benchmark::ClobberMemory();
        }
      }
      samples += static_cast<std::uint64_t>(n);
    }
    return samples;
  }

 private:
  OsdMesh mesh_;
  std::unique_ptr<Far::TopologyRefiner> refiner_;
  std::unique_ptr<Bfr::RefinerSurfaceFactory<>> factory_;
  int rate_;
  std::vector<float> coords_, patch_;
  float pos_[kBlock][3], nrm_[kBlock][3];
};

class FarMethod final : public Method {
 public:
  FarMethod(const fdtess::PolygonSoup& soup, int depth, bool refine_each_pass)
      : mesh_(osd_mesh(soup)), depth_(depth), refine_each_pass_(refine_each_pass) {
    if (!refine_each_pass_) refiner_ = refined(depth_);
  }
  std::uint64_t pass() override {
    if (refine_each_pass_) refiner_ = refined(depth_);
    const Far::PrimvarRefiner primvar(*refiner_);
    src_ = mesh_.points;
    for (int level = 1; level <= depth_; ++level) {
      dst_.resize(static_cast<std::size_t>(refiner_->GetLevel(level).GetNumVertices()));
      Point3* out = dst_.data();
      primvar.Interpolate(level, src_.data(), out);
      src_.swap(dst_);
    }
    const std::size_t n = src_.size();
    pos_.resize(n), du_.resize(n), dv_.resize(n);
    Point3 *pos = pos_.data(), *du = du_.data(), *dv = dv_.data();
    primvar.Limit(src_.data(), pos, du, dv);
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t b = k % kBlock;
      normal_of(du_[k].p, dv_[k].p, nrm_[b]);
      if (b == kBlock - 1 || k == n - 1) {
        benchmark::DoNotOptimize(nrm_);
        benchmark::ClobberMemory();
      }
    }
    benchmark::DoNotOptimize(pos_.data());
    if (refine_each_pass_) refiner_.reset();
    return n;
  }

 private:
  std::unique_ptr<Far::TopologyRefiner> refined(int depth) const {
    auto r = make_refiner(mesh_);
    Far::TopologyRefiner::UniformOptions uniform(depth);
    uniform.fullTopologyInLastLevel = true;  // Limit() needs the last level's vertex rings
    r->RefineUniform(uniform);
    return r;
  }
  OsdMesh mesh_;
  int depth_;
  bool refine_each_pass_;
  std::unique_ptr<Far::TopologyRefiner> refiner_;
  std::vector<Point3> src_, dst_, pos_, du_, dv_;
  float nrm_[kBlock][3];
};

// CGAL's Catmull-Clark on a Surface_mesh: the mesh is copied each pass, as the subdivision
// replaces it in place.
class CgalMethod final : public Method {
 public:
  using Mesh = CGAL::Surface_mesh<CGAL::Simple_cartesian<double>::Point_3>;
  CgalMethod(const fdtess::PolygonSoup& soup, int depth) : depth_(depth) {
    std::vector<Mesh::Vertex_index> vs;
    for (const auto& p : soup.positions) vs.push_back(mesh_.add_vertex({p[0], p[1], p[2]}));
    std::vector<Mesh::Vertex_index> face;
    for (std::size_t f = 0; f + 1 < soup.face_offsets.size(); ++f) {
      face.clear();
      for (std::uint32_t c = soup.face_offsets[f]; c < soup.face_offsets[f + 1]; ++c) face.push_back(vs[soup.face_vertices[c]]);
      if (mesh_.add_face(face) == Mesh::null_face()) throw std::runtime_error("CGAL rejected a face");
    }
  }
  std::uint64_t pass() override {
    Mesh m = mesh_;
    CGAL::Subdivision_method_3::CatmullClark_subdivision(m, CGAL::parameters::number_of_iterations(depth_));
    benchmark::DoNotOptimize(m.point(*m.vertices().begin()));
    return m.number_of_vertices();
  }

 private:
  Mesh mesh_;
  int depth_;
};

std::unique_ptr<Method> make_method(const std::string& method, const fdtess::PolygonSoup& soup, int depth) {
  if (method == "Fdtess") return std::make_unique<FdtessMethod>(soup, depth);
  if (method == "Bfr") return std::make_unique<BfrMethod>(soup, depth);
  if (method == "FarFull") return std::make_unique<FarMethod>(soup, depth, true);
  if (method == "FarPrimvar") return std::make_unique<FarMethod>(soup, depth, false);
  if (method == "Cgal") return std::make_unique<CgalMethod>(soup, depth);
  throw std::invalid_argument("unknown method " + method + " (Fdtess, Bfr, FarFull, FarPrimvar, Cgal)");
}

bool far_too_big(const std::string& method, const fdtess::PolygonSoup& soup, int depth) {
  const double per_vertex = method.starts_with("Far") ? kFarBytesPerVertex : method == "Cgal" ? kCgalBytesPerVertex : 0;
  return lattice_vertices(soup, depth) * per_vertex > kFarMaxBytes;
}

void run_benchmark(benchmark::State& state, const std::string& method, const std::string& mesh_name) {
  const int depth = static_cast<int>(state.range(0));
  const fdtess::PolygonSoup& soup = soup_for(mesh_name);
  const double vertices = lattice_vertices(soup, depth);
  if (far_too_big(method, soup, depth)) {
    state.SkipWithError(("not run: " + method + " would need over the 4 GiB cap here").c_str());
    for (auto _ : state) {
    }
    return;
  }
  const auto m = make_method(method, soup, depth);
  // One untimed pass first: every timed pass then sees the same warm state (Bfr's patch cache,
  // the allocator's heap), whatever the number of iterations Google Benchmark picks.
  m->pass();
  std::uint64_t samples = 0, passes = 0;
  for (auto _ : state) {
    samples += m->pass();
    ++passes;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(samples));
  state.counters["vertices_per_second"] = benchmark::Counter(vertices * static_cast<double>(passes), benchmark::Counter::kIsRate);
  state.counters["samples_per_pass"] = static_cast<double>(passes ? samples / passes : 0);
  state.counters["vertices_per_pass"] = vertices;
}

void register_all() {
  // A mesh file of the user's, e.g. a triangle mesh: fdtess against Bfr only (Far refines the
  // whole mesh, CGAL gives no limit), up to depth 6.
  if (const char* file = std::getenv("FDTESS_BENCH_MESH"))
    for (const char* method : {"Fdtess", "Bfr"}) {
      const std::string mesh = file;
      const std::string name = std::string(method) + "/" + mesh.substr(mesh.find_last_of('/') + 1);
      benchmark::RegisterBenchmark(name.c_str(), [=](benchmark::State& s) { run_benchmark(s, method, mesh); })
          ->ArgName("depth")
          ->Arg(4)
          ->Arg(5)
          ->Arg(6)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
    }
  for (const char* mesh : {"torus", "mixed"})
    for (const char* method : {"Fdtess", "Bfr", "FarFull", "FarPrimvar", "Cgal"}) {
      const std::string name = std::string(method) + "/" + mesh;
      benchmark::RegisterBenchmark(name.c_str(), [=](benchmark::State& s) { run_benchmark(s, method, mesh); })
          ->ArgName("depth")
          ->Arg(2)
          ->Arg(4)
          ->Arg(6)
          ->Arg(8)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
    }
}

}  // namespace

// One pass of a method, the only code callgrind counts (bench/instructions.sh): a warm-up pass
// first, as the benchmark's iterations after the first see warm caches (Bfr's patch cache).
extern "C" __attribute__((noinline)) std::uint64_t fdtess_bench_measured_pass(Method* m) { return m->pass(); }

int main(int argc, char** argv) {
  try {
    if (argc == 5 && !std::strcmp(argv[1], "--instructions")) {
      const std::string method = argv[2];
      const fdtess::PolygonSoup& soup = soup_for(argv[3]);
      const int depth = std::stoi(argv[4]);
      if (far_too_big(method, soup, depth)) throw std::invalid_argument("Far run over the memory cap");
      const auto m = make_method(method, soup, depth);
      m->pass();
      CALLGRIND_START_INSTRUMENTATION;
      const std::uint64_t samples = fdtess_bench_measured_pass(m.get());
      CALLGRIND_STOP_INSTRUMENTATION;
      std::printf("{\"method\":\"%s\",\"mesh\":\"%s\",\"depth\":%d,\"samples\":%llu,\"vertices\":%.0f}\n",
                  method.c_str(), argv[3], depth, static_cast<unsigned long long>(samples),
                  lattice_vertices(soup, depth));
      return 0;
    }
    register_all();
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "Error: %s\n", e.what());
    return 1;
  }
}
