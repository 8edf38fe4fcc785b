# libFuzzer targets (docs/RELIABILITY.md, "Fuzzing"). Configure with clang:
#   CC=clang CXX=clang++ cmake -S . -B build-fuzz -DFDTESS_BUILD_FUZZERS=ON -DFDTESS_BUILD_TESTS=OFF
# scripts/fuzz does this and runs them.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "FDTESS_BUILD_FUZZERS needs clang (libFuzzer): configure with CXX=clang++")
endif()

# The library is instrumented for coverage and checked by ASan and UBSan; UBSan stops at the
# first report so that libFuzzer records it as a crash.
set(FDTESS_FUZZ_SANITIZERS address,undefined)
set(FDTESS_FUZZ_FLAGS -fno-omit-frame-pointer -fno-sanitize-recover=undefined -g)
target_compile_options(fdtess_core PRIVATE
  -fsanitize=fuzzer-no-link,${FDTESS_FUZZ_SANITIZERS} ${FDTESS_FUZZ_FLAGS})

foreach(target fuzz_obj_reader fuzz_gltf_reader fuzz_pipeline)
  add_executable(${target} ${target}.cpp)
  target_compile_options(${target} PRIVATE
    -fsanitize=fuzzer,${FDTESS_FUZZ_SANITIZERS} ${FDTESS_FUZZ_FLAGS})
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,${FDTESS_FUZZ_SANITIZERS})
  target_link_libraries(${target} PRIVATE fdtess_core)
endforeach()
# GLB inputs keep their container valid under mutation (glb_mutator.cpp).
target_sources(fuzz_gltf_reader PRIVATE glb_mutator.cpp)
target_sources(fuzz_pipeline PRIVATE glb_mutator.cpp)
add_custom_target(fuzzers DEPENDS fuzz_obj_reader fuzz_gltf_reader fuzz_pipeline)
