// libFuzzer target for the glTF reader: read_gltf on the bytes, as JSON when they start with
// '{' (after blanks), else as GLB, so both containers and, from the Draco-compressed seeds,
// Draco decoding are reached. GLB inputs are mutated chunk by chunk (glb_mutator.cpp).
// The documented errors (InputError, UsageError, OutputError) are expected outcomes; anything
// else escapes and is a finding. Build and run: docs/RELIABILITY.md, "Fuzzing".
#include <cstddef>
#include <cstdint>

#include "fuzz_entries.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fdtess::fuzz::run_gltf_reader(std::span<const std::uint8_t>(data, size));
  return 0;
}
