// libFuzzer target for the whole pipeline at depth 1: read (OBJ or glTF, sniffed), build the
// control mesh, tessellate, write to a scratch folder in memory (fuzz_entries.h, run_pipeline).
// The documented errors (InputError, UsageError, OutputError) are expected outcomes; anything
// else escapes and is a finding. Build and run: docs/RELIABILITY.md, "Fuzzing".
#include <cstddef>
#include <cstdint>

#include "fuzz_entries.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fdtess::fuzz::run_pipeline(std::span<const std::uint8_t>(data, size));
  return 0;
}
