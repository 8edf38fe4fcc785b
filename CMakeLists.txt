cmake_minimum_required(VERSION 3.25)
project(fdtess VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the tessellator's inner loop is what users run.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(FDTESS_BUILD_TESTS "Build the test suite (needs GoogleTest and OpenSubdiv)" ON)
option(FDTESS_BUILD_BENCH "Build the benchmarks in bench/" OFF)
option(FDTESS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FDTESS_BUILD_FUZZERS "Build the libFuzzer targets in tests/fuzz (clang only)" OFF)
option(FDTESS_CGAL_CROSS_CHECK "Check every soup built against CGAL's polygon-mesh test and build, and against the analysis" OFF)

add_compile_options(-Wall -Wextra)
# No fused multiply-adds anywhere: the kernels' AVX-512 versions could fuse (AVX-512F has them),
# and the output must have the same bits on every processor.
add_compile_options(-ffp-contract=off)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  add_compile_options(-mmemcpy-strategy=vector_loop:2048:noalign,libcall:-1:noalign
                      -mmemset-strategy=vector_loop:2048:noalign,libcall:-1:noalign)
endif()
if(FDTESS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Every dependency comes from Debian's packages (scripts/setup installs them).
find_package(CGAL REQUIRED)          # Surface_mesh + polygon-soup repair (header-only use)
find_package(Threads REQUIRED)
find_package(draco REQUIRED)         # decoding KHR_draco_mesh_compression, encoding --draco
find_package(nlohmann_json REQUIRED) # tinygltf's JSON back end, --json / --stats output
find_package(CLI11 REQUIRED)         # the command line
find_package(TBB REQUIRED)           # parallel tessellation pipeline
if(NOT FDTESS_SANITIZE)
  find_package(mimalloc REQUIRED)    # the program's allocator, with huge pages (cli/allocator.cpp)
endif()

configure_file(src/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/fdtess/version.h @ONLY)

file(GLOB_RECURSE FDTESS_LIB_SOURCES CONFIGURE_DEPENDS src/*.cpp)
add_library(fdtess_core STATIC ${FDTESS_LIB_SOURCES})
target_include_directories(fdtess_core PUBLIC src ${CMAKE_CURRENT_BINARY_DIR}/generated)
# Surface_mesh with Simple_cartesian<double> needs no GMP/MPFR: use CGAL's headers only.
target_include_directories(fdtess_core SYSTEM PUBLIC ${CGAL_INCLUDE_DIRS})
target_include_directories(fdtess_core SYSTEM PRIVATE ${draco_INCLUDE_DIRS})
target_link_libraries(fdtess_core PUBLIC nlohmann_json::nlohmann_json TBB::tbb Threads::Threads
                      PRIVATE draco::draco_static)
# The row kernels and the sampled sub-patches take square roots of sums of squares, never
# negative: without errno to set, sqrt is one instruction, four square roots can share a vector,
# and the per-sample loop has no call-out branch.
set_source_files_properties(src/tess/row_kernel.cpp src/tess/four_row_kernel.cpp src/tess/small_patch.cpp PROPERTIES COMPILE_OPTIONS
                            -fno-math-errno)
# CGAL's is_polygon_soup_a_polygon_mesh repeats the control mesh's own analysis and takes a third
# of the time to build a large mesh: it runs in the sanitizer and fuzzing builds, whose job is
# to find the inputs on which the two would disagree.
if(FDTESS_CGAL_CROSS_CHECK OR FDTESS_SANITIZE OR FDTESS_BUILD_FUZZERS)
  target_compile_definitions(fdtess_core PRIVATE FDTESS_CGAL_CROSS_CHECK=1)
endif()

file(GLOB FDTESS_CLI_SOURCES CONFIGURE_DEPENDS cli/*.cpp)
add_executable(fdtess ${FDTESS_CLI_SOURCES})
target_link_libraries(fdtess PRIVATE fdtess_core CLI11::CLI11)
# mimalloc replaces malloc and operator new in the program, with huge pages (cli/allocator.cpp).
# The sanitizer build keeps its runtime's allocator, which checks every allocation.
if(NOT FDTESS_SANITIZE)
  target_link_libraries(fdtess PRIVATE mimalloc)
  target_compile_definitions(fdtess PRIVATE FDTESS_MIMALLOC=1)
endif()

install(TARGETS fdtess RUNTIME DESTINATION bin)
install(FILES man/fdtess.1 DESTINATION share/man/man1 OPTIONAL)

if(FDTESS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FDTESS_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(FDTESS_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
