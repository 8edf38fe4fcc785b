#include "out/obj_writer.h"

#include <charconv>
#include <cstring>
#include <string>
#include <vector>

#include "fdtess/version.h"
#include "out/float_text.h"
#include "out/lattice_numbering.h"
#include "out/output_file.h"
#include "out/vertex_stream.h"

namespace fdtess {
namespace {

// Text is assembled in a chunk of this size before it goes to the output.
constexpr std::size_t kChunk = 1 << 16;
// Longest text between two TextChunk::done(): with --triangles, a quad's two lines, each "f",
// 3 corners of " N/N/N" with N up to 20 digits and "\n" (a quad's one line of 4 corners is
// shorter), and the slack of put_corner's fixed-size copies past the end.
constexpr std::size_t kMaxIndexDigits = 20;
constexpr std::size_t kMaxCorner = 1 + 3 * kMaxIndexDigits + 2;
constexpr std::size_t kMaxLine = 2 * (1 + 3 * kMaxCorner + 1) + kMaxIndexDigits;
static_assert(kMaxLine >= 1 + 4 * kMaxCorner + 1 + kMaxIndexDigits, "a quad's line fits too");

class TextChunk {
 public:
  explicit TextChunk(OutputFile& out) : out_(out), text_(kChunk + kMaxLine) {}
  ~TextChunk() = default;
  // Room for one more line; the caller advances end().
  char* end() { return text_.data() + used_; }
  void done(char* end) {
    used_ = static_cast<std::size_t>(end - text_.data());
    if (used_ >= kChunk) flush();
  }
  void flush() {
    out_.write(text_.data(), used_);
    used_ = 0;
  }

 private:
  OutputFile& out_;
  std::vector<char> text_;
  std::size_t used_ = 0;
};

// "tag x y ..." with `count` floats, and the line's end.
char* put_floats(char* p, const char* tag, const float* v, int count) {
  for (const char* t = tag; *t; ++t) *p++ = *t;
  for (int a = 0; a < count; ++a) {
    *p++ = ' ';
    p = float_text_shortest(p, v[a]);
  }
  *p++ = '\n';
  return p;
}

// "v", then "vt" (texture coordinates, v up as OBJ has it) when there are any, then "vn": each
// vertex's lines carry the same index, so a face corner names one index thrice.
class ObjVertexWriter : public VertexWriter {
 public:
  ObjVertexWriter(TextChunk& text, bool uvs) : text_(text), uvs_(uvs) {}
  void vertices(std::span<const FloatVertex> run) override {
    for (const FloatVertex& v : run) {
      char* p = put_floats(text_.end(), "v", v.position, 3);
      if (uvs_) p = put_floats(p, "vt", v.uv, 2);
      text_.done(put_floats(p, "vn", v.normal, 3));
    }
  }

 private:
  TextChunk& text_;
  bool uvs_;
};

// " N//N", or " N/N/N" with texture coordinates, with N the 1-based index. N is formatted
// once and copied as a fixed kMaxIndexDigits bytes, whatever its length (the line's buffer has
// the slack): two moves instead of a loop a digit.
char* put_corner(char* p, std::uint64_t index, bool uvs) {
  char number[kMaxIndexDigits] = {};  // whole, so that the fixed-size copies copy no indeterminate bytes
  const auto digits = static_cast<std::size_t>(std::to_chars(number, number + kMaxIndexDigits, index + 1).ptr - number);
  *p++ = ' ';
  std::memcpy(p, number, kMaxIndexDigits);
  p += digits;
  *p++ = '/';
  if (uvs) {
    std::memcpy(p, number, kMaxIndexDigits);
    p += digits;
  }
  *p++ = '/';
  std::memcpy(p, number, kMaxIndexDigits);
  return p + digits;
}

char* put_face(char* p, bool uvs, std::initializer_list<std::uint64_t> corners) {
  *p++ = 'f';
  for (std::uint64_t c : corners) p = put_corner(p, c, uvs);
  *p++ = '\n';
  return p;
}

}  // namespace

WriteResult write_obj(const Tessellator& tessellator, const WriteOptions& options) {
  return write_obj(tessellator, LatticeNumbering(tessellator.welding_mesh(), tessellator.lattice_size()), options);
}

WriteResult write_obj(const Tessellator& tessellator, const LatticeNumbering& numbering,
                      const WriteOptions& options) {
  const bool uvs = tessellator.has_uvs();
  const std::uint64_t quads = numbering.triangle_count() / 2;
  OutputFile out(options.path);
  out.write(std::string("# fdtess ") + kVersion + ": " + std::to_string(numbering.vertex_count()) +
            " vertices, " +
            std::to_string(options.triangles ? 2 * quads : quads) +
            (options.triangles ? " triangles\n" : " quads\n"));
  TextChunk text(out);
  ObjVertexWriter vertices(text, uvs);
  WorkMeter meter(options, vertex_pass_faces(numbering) + numbering.range().size());
  run_vertex_pass(tessellator, numbering, vertices, meter.options().cancelled);
  for_each_quad(numbering, meter.options().cancelled,
                [&](std::uint64_t a, std::uint64_t b, std::uint64_t c, std::uint64_t d) {
                  if (options.triangles) {
                    text.done(put_face(put_face(text.end(), uvs, {a, b, c}), uvs, {a, c, d}));
                  } else {
                    text.done(put_face(text.end(), uvs, {a, b, c, d}));
                  }
                });
  meter.finish();
  text.flush();
  out.commit();
  WriteResult result;
  result.vertices = numbering.vertex_count();
  result.triangles = numbering.triangle_count();
  result.bytes = out.size();
  return result;
}

}  // namespace fdtess
