#include "io/face_origins.h"

#include <algorithm>
#include <charconv>
#include <stdexcept>

namespace fdtess {

std::string line_label(std::uint64_t line) {
  char text[32] = "line ";
  const auto end = std::to_chars(text + 5, text + sizeof text, line).ptr;
  return std::string(text, static_cast<std::size_t>(end - text));
}

void FaceOrigins::add_line_in_new_run(std::uint64_t line) {
  // A line past 32 bits (a file of over four billion lines) keeps its number in its text.
  if (line >= kNoNumber) {
    add_place(line_label(line));
    return;
  }
  continue_run(kLines);
  numbers_.push_back(static_cast<std::uint32_t>(line));
}

void FaceOrigins::add_place(std::string_view place) {
  continue_run(place);
  numbers_.push_back(kNoNumber);
}

void FaceOrigins::add_copy(const FaceOrigins& other, std::size_t f) {
  continue_run(other.run_of(f).text);
  numbers_.push_back(other.numbers_[f]);
}

std::string FaceOrigins::operator[](std::size_t f) const {
  const std::string& text = run_of(f).text;  // kLines when the face has a number
  return numbers_[f] == kNoNumber ? text : line_label(numbers_[f]);
}

std::vector<std::string> FaceOrigins::texts() const {
  std::vector<std::string> out;
  out.reserve(size());
  for (std::size_t f = 0; f < size(); ++f) out.push_back((*this)[f]);
  return out;
}

const FaceOrigins::Run& FaceOrigins::run_of(std::size_t f) const {
  if (f >= size()) throw std::out_of_range("face " + std::to_string(f) + " has no origin");
  // The last run that starts at or before f; the first run starts at face 0.
  const auto after = std::upper_bound(runs_.begin(), runs_.end(), f,
                                      [](std::size_t face, const Run& r) { return face < r.first_face; });
  return *(after - 1);
}

void FaceOrigins::continue_run(std::string_view text) {
  if (runs_.empty() || runs_.back().text != text) runs_.push_back({size(), std::string(text)});
  in_line_run_ = runs_.back().text == kLines;
}

}  // namespace fdtess
