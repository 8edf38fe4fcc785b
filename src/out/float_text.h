#pragma once
// Floats as text, with std::to_chars: locale-free, exact, and the same bytes on every run.
#include <charconv>
#include <string>
#include <system_error>

namespace fdtess {

// Longest text of float_text_shortest: "-1.17549435e-38".
inline constexpr int kFloatTextWidth = 15;

// The shortest text that reads back as the same float. Returns the end of what was written
// into `out`, which needs kFloatTextWidth characters.
inline char* float_text_shortest(char* out, float value) {
  return std::to_chars(out, out + kFloatTextWidth, value).ptr;
}

// Nine significant digits (enough to name any float exactly), as glTF bounds are written,
// right-aligned in a field of kFloatTextWidth characters so that the text can be patched in
// place later: JSON allows the leading blanks.
inline std::string float_text_fixed_width(float value) {
  char digits[32];
  const char* end =
      std::to_chars(digits, digits + sizeof digits, double(value), std::chars_format::general, 9).ptr;
  std::string s(static_cast<const char*>(digits), end);
  return std::string(kFloatTextWidth - s.size(), ' ') + s;
}

}  // namespace fdtess
