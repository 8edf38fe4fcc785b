#pragma once
// The text primitives the OBJ and MTL readers share: blanks, a line's fields, numbers.
// Both formats are Wavefront's and split lines the same way, so they must agree on what a
// field and a number are.
#include <cstddef>
#include <optional>
#include <string_view>

namespace fdtess {

inline bool is_blank(char c) {
  return c == ' ' || c == '\t' || c == '\v' || c == '\f' || c == '\r';
}

// The whitespace-separated fields of one line; a field starting with '#' ends the line.
class Fields {
 public:
  explicit Fields(std::string_view line) : line_(line), rest_(line) {}

  std::optional<std::string_view> next() {
    std::size_t i = 0;
    while (i < rest_.size() && is_blank(rest_[i])) ++i;
    std::size_t j = i;
    while (j < rest_.size() && !is_blank(rest_[j])) ++j;
    const std::string_view field = rest_.substr(i, j - i);
    rest_.remove_prefix(j);
    if (field.empty() || field[0] == '#') {
      rest_ = {};
      return std::nullopt;
    }
    return field;
  }
  // The rest of the line without its surrounding blanks, taken whole: file names may hold
  // spaces. Empty when only a comment is left.
  std::string_view rest() {
    std::string_view r = rest_;
    rest_ = {};
    while (!r.empty() && is_blank(r.front())) r.remove_prefix(1);
    while (!r.empty() && is_blank(r.back())) r.remove_suffix(1);
    return r.starts_with('#') ? std::string_view{} : r;
  }
  // 1-based column of a field returned by next(), for messages.
  std::size_t column(std::string_view field) const {
    return static_cast<std::size_t>(field.data() - line_.data()) + 1;
  }

 private:
  std::string_view line_, rest_;
};

// A whole field as a decimal number, as strtod reads it but independent of the locale
// (a leading '+' is allowed, "3.1+e2" is not a number). Infinities and NaN are returned.
std::optional<double> parse_number(std::string_view s);

}  // namespace fdtess
