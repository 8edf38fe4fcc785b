#include "out/obj_writer.h"

#include <charconv>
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
// Longest line: "f" and 4 corners of " N//N" with N up to 20 digits.
constexpr std::size_t kMaxLine = 1 + 4 * (1 + 20 + 2 + 20) + 1;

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

char* put_vec3(char* p, const char* tag, const float v[3]) {
  for (const char* t = tag; *t; ++t) *p++ = *t;
  for (int a = 0; a < 3; ++a) {
    *p++ = ' ';
    p = float_text_shortest(p, v[a]);
  }
  *p++ = '\n';
  return p;
}

class ObjVertexWriter : public VertexWriter {
 public:
  explicit ObjVertexWriter(TextChunk& text) : text_(text) {}
  void vertices(std::span<const FloatVertex> run) override {
    for (const FloatVertex& v : run) {
      char* p = put_vec3(text_.end(), "v", v.position);
      text_.done(put_vec3(p, "vn", v.normal));
    }
  }

 private:
  TextChunk& text_;
};

// " N//N" with N the 1-based index.
char* put_corner(char* p, std::uint64_t index) {
  *p++ = ' ';
  char* start = p;
  p = std::to_chars(p, p + 20, index + 1).ptr;
  const std::size_t digits = static_cast<std::size_t>(p - start);
  *p++ = '/';
  *p++ = '/';
  for (std::size_t k = 0; k < digits; ++k) *p++ = start[k];
  return p;
}

char* put_face(char* p, std::initializer_list<std::uint64_t> corners) {
  *p++ = 'f';
  for (std::uint64_t c : corners) p = put_corner(p, c);
  *p++ = '\n';
  return p;
}

}  // namespace

WriteResult write_obj(const Tessellator& tessellator, const WriteOptions& options) {
  const LatticeNumbering numbering(tessellator.quad_mesh(), tessellator.lattice_size());
  const std::uint64_t quads = numbering.triangle_count() / 2;
  OutputFile out(options.path);
  out.write(std::string("# fdtess ") + kVersion + ": " + std::to_string(numbering.vertex_count()) +
            " vertices, " +
            std::to_string(options.triangles ? 2 * quads : quads) +
            (options.triangles ? " triangles\n" : " quads\n"));
  TextChunk text(out);
  ObjVertexWriter vertices(text);
  WorkMeter meter(options, vertex_pass_faces(numbering) + numbering.range().size());
  run_vertex_pass(tessellator, numbering, vertices, meter.options().cancelled);
  for_each_quad(numbering, meter.options().cancelled,
                [&](std::uint64_t a, std::uint64_t b, std::uint64_t c, std::uint64_t d) {
                  if (options.triangles) {
                    text.done(put_face(put_face(text.end(), {a, b, c}), {a, c, d}));
                  } else {
                    text.done(put_face(text.end(), {a, b, c, d}));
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
