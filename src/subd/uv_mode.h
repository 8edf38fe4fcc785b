#pragma once
// How texture coordinates are subdivided: OpenSubdiv's face-varying linear-interpolation
// options (Sdc::Options::FVarLinearInterpolation), under the names users know from Blender.
//   kLinear       FVAR_LINEAR_ALL         bilinear across every face (OpenSubdiv's default)
//   kBoundaries   FVAR_LINEAR_BOUNDARIES  smooth inside UV islands, island borders linear
//                                         (Blender's "Keep Boundaries"; fdtess's default)
//   kCornersOnly  FVAR_LINEAR_CORNERS_ONLY  smooth borders, island corners kept
//   kCornersPlus1 FVAR_LINEAR_CORNERS_PLUS1 ... and junctions of three or more islands
//   kCornersPlus2 FVAR_LINEAR_CORNERS_PLUS2 ... and concave corners
//   kSmooth       FVAR_LINEAR_NONE        everything smoothed
//   kNone         texture coordinates are dropped
#include <optional>
#include <string_view>

namespace fdtess {

enum class UvMode { kNone, kLinear, kBoundaries, kCornersOnly, kCornersPlus1, kCornersPlus2, kSmooth };

inline constexpr UvMode kAllUvModes[] = {UvMode::kNone,         UvMode::kLinear,
                                         UvMode::kBoundaries,   UvMode::kCornersOnly,
                                         UvMode::kCornersPlus1, UvMode::kCornersPlus2,
                                         UvMode::kSmooth};

// The command line's name of a mode: none, linear, boundaries, corners-only, corners-plus1,
// corners-plus2, smooth.
constexpr const char* uv_mode_name(UvMode mode) {
  switch (mode) {
    case UvMode::kNone: return "none";
    case UvMode::kLinear: return "linear";
    case UvMode::kBoundaries: return "boundaries";
    case UvMode::kCornersOnly: return "corners-only";
    case UvMode::kCornersPlus1: return "corners-plus1";
    case UvMode::kCornersPlus2: return "corners-plus2";
    case UvMode::kSmooth: return "smooth";
  }
  return "none";
}

inline std::optional<UvMode> parse_uv_mode(std::string_view name) {
  for (UvMode m : kAllUvModes)
    if (name == uv_mode_name(m)) return m;
  return std::nullopt;
}

}  // namespace fdtess
