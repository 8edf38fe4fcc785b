#pragma once
// What each fuzz target does with one input, shared by the libFuzzer targets (fuzz_*.cpp) and
// by the regression test that replays every input they found (test_fuzz_regressions.cpp).
//
// Each entry returns how the input ended: accepted, or refused with one of fdtess's documented
// errors (util/error.h). Any other outcome is a bug and is left to escape: another exception
// type (std::logic_error, std::bad_alloc, a library's own), a crash or a sanitizer report.
#include <stdlib.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <span>
#include <sstream>
#include <string>
#include <string_view>

#include "io/gltf_reader.h"
#include "io/obj_reader.h"
#include "mesh/control_mesh.h"
#include "out/mesh_writer.h"
#include "tess/tessellator.h"
#include "util/error.h"

namespace fdtess::fuzz {

enum class Outcome { kAccepted, kInputError, kUsageError, kOutputError };

inline const char* outcome_name(Outcome o) {
  switch (o) {
    case Outcome::kAccepted: return "accepted";
    case Outcome::kInputError: return "InputError";
    case Outcome::kUsageError: return "UsageError";
    case Outcome::kOutputError: return "OutputError";
  }
  return "?";
}

// Runs `body`, mapping the documented errors to outcomes; anything else propagates.
template <class Body>
Outcome documented_outcome(Body&& body) {
  try {
    body();
    return Outcome::kAccepted;
  } catch (const InputError&) {
    return Outcome::kInputError;
  } catch (const UsageError&) {
    return Outcome::kUsageError;
  } catch (const OutputError&) {
    return Outcome::kOutputError;
  }
}

// A scratch folder for the whole process, in memory (tmpfs) where the system has one: the
// glTF reader resolves relative URIs in it (it stays empty, so they name nothing) and the
// pipeline writes its outputs there. Removed at exit.
inline const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    std::error_code ec;
    std::filesystem::path base = "/dev/shm";
    if (!std::filesystem::is_directory(base, ec) || ::access(base.c_str(), W_OK) != 0)
      base = std::filesystem::temp_directory_path();
    std::string pattern = (base / "fdtess-fuzz-XXXXXX").string();
    if (!::mkdtemp(pattern.data())) std::abort();
    std::filesystem::create_directory(std::filesystem::path(pattern) / "empty", ec);
    static std::filesystem::path remove_at_exit;
    remove_at_exit = pattern;
    std::atexit([] {
      std::error_code ignored;
      std::filesystem::remove_all(remove_at_exit, ignored);
    });
    return std::filesystem::path(pattern);
  }();
  return dir;
}

// The container the content suggests: JSON when the first non-blank byte is '{', else GLB
// (which the "glTF" magic also selects), so garbage exercises the GLB header checks.
inline GltfContainer guess_container(std::span<const std::uint8_t> bytes) {
  for (const std::uint8_t b : bytes) {
    if (b == ' ' || b == '\t' || b == '\r' || b == '\n') continue;
    return b == '{' ? GltfContainer::kJson : GltfContainer::kBinary;
  }
  return GltfContainer::kBinary;
}

// As read_input's sniffing: "glTF" or a '{' first is glTF, anything else OBJ.
inline bool looks_like_gltf(std::span<const std::uint8_t> bytes) {
  const std::string_view head(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  if (head.starts_with("glTF")) return true;
  const std::size_t first = head.find_first_not_of(" \t\r\n");
  return first != head.npos && head[first] == '{';
}

inline PolygonSoup read_obj_bytes(std::span<const std::uint8_t> bytes) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
  return read_obj(in, "fuzz.obj");
}

inline PolygonSoup read_gltf_bytes(std::span<const std::uint8_t> bytes) {
  GltfSource source;
  source.name = "fuzz.gltf";
  source.base_dir = (scratch_dir() / "empty").string();
  source.container = guess_container(bytes);
  return read_gltf(bytes, source);
}

inline Outcome run_obj_reader(std::span<const std::uint8_t> bytes) {
  return documented_outcome([&] { read_obj_bytes(bytes); });
}

inline Outcome run_gltf_reader(std::span<const std::uint8_t> bytes) {
  return documented_outcome([&] { read_gltf_bytes(bytes); });
}

// A broken promise of the writer's contract: reported as a crash, so that libFuzzer keeps it.
[[noreturn]] inline void contract_broken(const char* what) {
  std::fprintf(stderr, "fdtess fuzz: %s\n", what);
  std::abort();
}

// The whole pipeline at depth 1: read (format sniffed), build the control mesh, tessellate,
// write to the scratch folder in one of five ways picked by the bytes' sum (GLB, glTF, OBJ,
// PLY to a file; GLB to /dev/null, which takes the bounds-first path of a pipe). Checks that a
// file's size is what the writer reported, and for GLB what predicted_output_bytes promised.
inline Outcome run_pipeline(std::span<const std::uint8_t> bytes) {
  return documented_outcome([&] {
    PolygonSoup soup = looks_like_gltf(bytes) ? read_gltf_bytes(bytes) : read_obj_bytes(bytes);
    TessellationOptions tess;
    tess.depth = 1;
    if (soup.boundary_tag) tess.boundary = *soup.boundary_tag;
    const ControlMesh control = build_control_mesh(std::move(soup));
    const Tessellator tessellator(control, tess);

    unsigned sum = 0;
    for (const std::uint8_t b : bytes) sum += b;
    static constexpr OutputFormat kFormats[] = {OutputFormat::kGlb, OutputFormat::kGltf,
                                                OutputFormat::kObj, OutputFormat::kPly,
                                                OutputFormat::kGlb};
    const unsigned way = sum % 5;
    WriteOptions out;
    out.format = kFormats[way];
    out.triangles = (sum / 5) % 2 == 1;
    out.max_output_bytes = std::uint64_t{64} << 20;  // far above what depth 1 of a small input needs
    out.path = way == 4 ? std::string("/dev/null")
                        : (scratch_dir() / (std::string("out.") + output_format_name(out.format))).string();
    const WriteResult result = write_tessellation(tessellator, out);

    if (way == 4 || out.format == OutputFormat::kGltf) return;
    const std::uint64_t on_disk = std::filesystem::file_size(out.path);
    if (on_disk != result.bytes) contract_broken("file size differs from WriteResult::bytes");
    const std::uint64_t predicted = predicted_output_bytes(tessellator, out);
    if (out.format == OutputFormat::kGlb ? on_disk != predicted : on_disk > predicted)
      contract_broken("output size breaks predicted_output_bytes");
  });
}

}  // namespace fdtess::fuzz
