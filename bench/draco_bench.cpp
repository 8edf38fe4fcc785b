// One timed write of a tessellation, uncompressed or with Draco, for bench/draco_vs_depth.sh:
//
//   draco_bench MESH.obj DEPTH OUT.glb|OUT.gltf [--draco] [--chunk N] [--level L]
//
// prints one JSON line: {"vertices":..,"triangles":..,"bytes":..,"chunks":..,"seconds":..,
// "peak_rss_bytes":..}. seconds covers the write alone (evaluation, encoding, file); the peak
// RSS is the process's, from getrusage, input and control mesh included.
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>

#include "io/obj_reader.h"
#include "mesh/control_mesh.h"
#include "out/draco_chunks.h"
#include "out/mesh_writer.h"
#include "tess/tessellator.h"

int main(int argc, char** argv) {
  using namespace fdtess;
  if (argc < 4) {
    std::fprintf(stderr, "usage: draco_bench MESH.obj DEPTH OUT [--draco] [--chunk N] [--level L]\n");
    return 2;
  }
  WriteOptions write;
  write.path = argv[3];
  write.format = std::string(argv[3]).ends_with(".gltf") ? OutputFormat::kGltf : OutputFormat::kGlb;
  DracoOptions draco;
  bool compress = false;
  for (int a = 4; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--draco")) compress = true;
    else if (!std::strcmp(argv[a], "--chunk") && a + 1 < argc) draco.chunk_vertices = std::stoull(argv[++a]);
    else if (!std::strcmp(argv[a], "--level") && a + 1 < argc) draco.level = std::stoi(argv[++a]);
  }
  if (compress) write.draco = draco;
  const ControlMesh control = build_control_mesh(read_obj_file(argv[1]));
  const Tessellator tessellator(control, {std::stoi(argv[2]), BoundaryMode::kEdgeAndCorner, true});
  const auto start = std::chrono::steady_clock::now();
  const WriteResult r = write_tessellation(tessellator, write);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::size_t chunks = compress ? plan_chunks(tessellator, draco.chunk_vertices).size() : 1;
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  std::printf("{\"vertices\":%llu,\"triangles\":%llu,\"bytes\":%llu,\"chunks\":%zu,\"seconds\":%.3f,"
              "\"peak_rss_bytes\":%lld}\n",
              static_cast<unsigned long long>(r.vertices), static_cast<unsigned long long>(r.triangles),
              static_cast<unsigned long long>(r.bytes), chunks, seconds,
              static_cast<long long>(usage.ru_maxrss) * 1024);
}
