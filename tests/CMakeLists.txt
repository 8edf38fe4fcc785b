find_package(GTest REQUIRED)

# Debian's OpenSubdiv CMake config names a static libosdCPU.a that the package does not ship,
# so find_package(OpenSubdiv) fails: find the headers and the shared library directly.
find_path(OSD_INCLUDE_DIR opensubdiv/far/topologyRefiner.h REQUIRED)
find_library(OSD_CPU_LIBRARY NAMES osdCPU REQUIRED)

file(GLOB FDTESS_TEST_SOURCES CONFIGURE_DEPENDS *.cpp)
add_executable(fdtess_tests ${FDTESS_TEST_SOURCES})
target_include_directories(fdtess_tests SYSTEM PRIVATE ${OSD_INCLUDE_DIR})
target_link_libraries(fdtess_tests PRIVATE fdtess_core ${OSD_CPU_LIBRARY} GTest::gtest GTest::gtest_main)
target_compile_definitions(fdtess_tests PRIVATE
  FDTESS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  FDTESS_BINARY="$<TARGET_FILE:fdtess>")
add_dependencies(fdtess_tests fdtess)

# The heap-counting test replaces the global operator new, so it gets a binary of its own.
add_executable(fdtess_memory_tests memory/test_tessellator_memory.cpp)
target_link_libraries(fdtess_memory_tests PRIVATE fdtess_core GTest::gtest GTest::gtest_main)
target_compile_definitions(fdtess_memory_tests PRIVATE FDTESS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

include(GoogleTest)
gtest_discover_tests(fdtess_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
gtest_discover_tests(fdtess_memory_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# The render test: the input and fdtess's output of it drawn by three.js in headless Chromium
# (tests/render, installed by scripts/setup) and compared as a person would look at them.
add_test(NAME render_boxtextured
  COMMAND node ${CMAKE_CURRENT_SOURCE_DIR}/render/render_test.mjs
          --fdtess $<TARGET_FILE:fdtess>
          --input ${CMAKE_CURRENT_SOURCE_DIR}/data/io/gltf/BoxTextured.glb
          --work ${CMAKE_CURRENT_BINARY_DIR}/render_boxtextured --depth 3)
set_tests_properties(render_boxtextured PROPERTIES TIMEOUT 600)
# compare.mjs's metrics on images small enough to check by hand; no browser.
add_test(NAME render_compare_metrics COMMAND node --test ${CMAKE_CURRENT_SOURCE_DIR}/render/compare_test.mjs)
