#include "io/obj_text.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <system_error>

namespace fdtess {

std::optional<double> parse_number(std::string_view s) {
  if (s.size() > 1 && s[0] == '+' && s[1] != '-' && s[1] != '+') s.remove_prefix(1);
  const char* end = s.data() + s.size();
  double value = 0;
  auto [stop, ec] = std::from_chars(s.data(), end, value, std::chars_format::general);
  if (stop != end) return std::nullopt;
  if (ec == std::errc::result_out_of_range) {
    // Underflow gives a denormal or zero, overflow an infinity, as strtod does.
    long double wide = 0;
    auto [wide_stop, wide_ec] = std::from_chars(s.data(), end, wide, std::chars_format::general);
    if (wide_stop != end || wide_ec != std::errc()) return std::nullopt;
    if (std::fabs(wide) > std::numeric_limits<double>::max()) {
      return wide > 0 ? std::numeric_limits<double>::infinity()
                      : -std::numeric_limits<double>::infinity();
    }
    return static_cast<double>(wide);
  }
  if (ec != std::errc()) return std::nullopt;
  return value;
}

}  // namespace fdtess
