// A libFuzzer custom mutator that keeps a GLB a GLB (glTF 2.0, 4.4: a 12-byte header, then
// chunks of length, type and data). Byte-level mutation of a GLB almost always breaks a
// length field, so the reader stops at the container check and never sees the JSON or the
// binary chunk (a Draco bitstream among them). Here one chunk is mutated on its own and the
// file is rebuilt with every length right; one mutation in four is still of the raw bytes, so
// the container checks stay fuzzed too. Anything that is not a GLB is mutated as raw bytes.
// Linked into fuzz_gltf_reader and fuzz_pipeline (tests/fuzz/CMakeLists.txt).
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

extern "C" std::size_t LLVMFuzzerMutate(std::uint8_t* data, std::size_t size, std::size_t max_size);

namespace {

struct GlbChunk {
  std::uint32_t type = 0;
  std::vector<std::uint8_t> data;
};

std::uint32_t load_u32(const std::uint8_t* p) {
  std::uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}
void store_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
  out.insert(out.end(), p, p + 4);
}

// The chunks of a well-formed GLB, or nothing.
std::vector<GlbChunk> glb_chunks(const std::uint8_t* data, std::size_t size) {
  std::vector<GlbChunk> chunks;
  if (size < 12 || std::memcmp(data, "glTF", 4) != 0 || load_u32(data + 8) != size) return {};
  for (std::size_t at = 12; at < size;) {
    if (size - at < 8) return {};
    const std::uint32_t length = load_u32(data + at);
    if (length > size - at - 8) return {};
    chunks.push_back({load_u32(data + at + 4), {data + at + 8, data + at + 8 + length}});
    at += 8 + length;
  }
  return chunks;
}

std::size_t mutate_glb(std::uint8_t* data, std::size_t size, std::size_t max_size,
                              unsigned seed) {
  std::minstd_rand random(seed);
  std::vector<GlbChunk> chunks = glb_chunks(data, size);
  if (chunks.empty() || random() % 4 == 0) return LLVMFuzzerMutate(data, size, max_size);

  GlbChunk& chunk = chunks[random() % chunks.size()];
  const std::size_t room = max_size > size ? max_size - size : 0;
  chunk.data.resize(chunk.data.size() + room);
  chunk.data.resize(LLVMFuzzerMutate(chunk.data.data(), chunk.data.size() - room, chunk.data.size()));

  std::vector<std::uint8_t> out = {'g', 'l', 'T', 'F'};
  store_u32(out, 2);
  store_u32(out, 0);  // total length, below
  for (GlbChunk& c : chunks) {
    const std::uint8_t pad = c.type == 0x4E4F534Au ? ' ' : 0;  // "JSON" pads with spaces
    while (c.data.size() % 4 != 0) c.data.push_back(pad);
    store_u32(out, static_cast<std::uint32_t>(c.data.size()));
    store_u32(out, c.type);
    out.insert(out.end(), c.data.begin(), c.data.end());
  }
  const auto total = static_cast<std::uint32_t>(out.size());
  std::memcpy(out.data() + 8, &total, 4);
  if (out.size() > max_size) return LLVMFuzzerMutate(data, size, max_size);
  std::memcpy(data, out.data(), out.size());
  return out.size();
}

}  // namespace

extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t* data, std::size_t size,
                                               std::size_t max_size, unsigned seed) {
  return mutate_glb(data, size, max_size, seed);
}
