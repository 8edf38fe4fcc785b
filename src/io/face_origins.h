#pragma once
// Where each face of a soup came from, for messages: "line 12" for a face of an OBJ file,
// "mesh 0 primitive 1" for one of a glTF file.
//
// A large mesh has a face for every few dozen bytes of input, and the soup lives as long as the
// run, so an origin is not a string per face (32 bytes, and a heap block past 15 characters):
// each face keeps a number (its line, 4 bytes), and runs of consecutive faces share the text
// before it ("line", or a whole glTF place).
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace fdtess {

// "line 12": how every message names a line of a text file (OBJ, MTL), and a face read from one.
std::string line_label(std::uint64_t line);

class FaceOrigins {
 public:
  // The next face came from line `line` of a text file: "line 12". Inline: it runs for every
  // face of an OBJ file.
  void add_line(std::uint64_t line) {
    if (in_line_run_ && line < kNoNumber) {
      numbers_.push_back(static_cast<std::uint32_t>(line));
      return;
    }
    add_line_in_new_run(line);
  }
  // The next face came from `place`, which says it all: "mesh 0 primitive 1".
  void add_place(std::string_view place);
  // The next face came from where face f of `other` came from.
  void add_copy(const FaceOrigins& other, std::size_t f);

  // Faces given an origin, the first size() of the soup.
  std::size_t size() const { return numbers_.size(); }
  bool has(std::size_t f) const { return f < size(); }
  // Face f's origin ("line 12"), for f < size().
  std::string operator[](std::size_t f) const;
  // Every face's origin, in face order.
  std::vector<std::string> texts() const;

  void reserve(std::size_t faces) { numbers_.reserve(faces); }

 private:
  static constexpr std::uint32_t kNoNumber = 0xFFFFFFFF;
  // The text of a run of faces that keep their line numbers (the places of others are whole).
  static constexpr std::string_view kLines = "line";
  struct Run {
    std::size_t first_face;
    std::string text;  // kLines, or a whole place
  };
  const Run& run_of(std::size_t f) const;
  void add_line_in_new_run(std::uint64_t line);
  // Continues the last run when it has this text, else starts one at the next face.
  void continue_run(std::string_view text);

  std::vector<Run> runs_;
  std::vector<std::uint32_t> numbers_;  // per face: its line, or kNoNumber after a whole place
  bool in_line_run_ = false;            // the last run's text is kLines
};

}  // namespace fdtess
