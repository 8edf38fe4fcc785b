# Benchmarks (FDTESS_BUILD_BENCH=ON); bench/rss_vs_depth.sh builds and runs them.

# Debian's OpenSubdiv CMake config names a static libosdCPU.a that the package does not ship,
# so find_package(OpenSubdiv) fails: find the headers and the shared library directly.
find_path(OSD_INCLUDE_DIR opensubdiv/far/topologyRefiner.h REQUIRED)
find_library(OSD_CPU_LIBRARY NAMES osdCPU REQUIRED)

# Standalone on purpose: it measures OpenSubdiv's memory, so it links nothing of fdtess's.
add_executable(osd_uniform osd_uniform.cpp)
target_include_directories(osd_uniform SYSTEM PRIVATE ${OSD_INCLUDE_DIR})
target_link_libraries(osd_uniform PRIVATE ${OSD_CPU_LIBRARY})

# Draco output against the uncompressed GLB and gltf-transform (bench/draco_vs_depth.sh).
add_executable(draco_bench draco_bench.cpp)
target_link_libraries(draco_bench PRIVATE fdtess_core)

# The tessellator alone against OpenSubdiv Bfr and Far and CGAL's Catmull-Clark, side by side in
# one run (Google Benchmark; CGAL is header-only, on fdtess_core's include path);
# bench/instructions.sh counts its instructions per sample under callgrind, bench/plot.sh plots it.
find_package(benchmark REQUIRED)
add_executable(tessellate tessellate.cpp)
target_include_directories(tessellate SYSTEM PRIVATE ${OSD_INCLUDE_DIR})
target_link_libraries(tessellate PRIVATE fdtess_core ${OSD_CPU_LIBRARY} benchmark::benchmark)

# The row kernels alone, each version of the four-row kernel by name (bench/kernels.cpp): the
# versions the tessellator does not pick on this processor are timed too.
add_executable(kernels kernels.cpp)
target_link_libraries(kernels PRIVATE fdtess_core benchmark::benchmark)
