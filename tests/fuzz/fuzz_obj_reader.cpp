// libFuzzer target for the OBJ reader: read_obj over an istream of the bytes.
// The documented errors (InputError, UsageError, OutputError) are expected outcomes; anything
// else escapes and is a finding. Build and run: docs/RELIABILITY.md, "Fuzzing".
#include <cstddef>
#include <cstdint>

#include "fuzz_entries.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fdtess::fuzz::run_obj_reader(std::span<const std::uint8_t>(data, size));
  return 0;
}
