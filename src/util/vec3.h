#pragma once
// A 3-vector templated on its scalar, so the tessellator's kernels can run on double in
// production and on an operation-counting scalar in the Table 1 test.
#include <array>
#include <cmath>

namespace fdtess {

template <class T>
struct Vec3 {
  T x{}, y{}, z{};

  Vec3& operator+=(const Vec3& o) {
    x += o.x;
    y += o.y;
    z += o.z;
    return *this;
  }
  friend Vec3 operator+(const Vec3& a, const Vec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
  friend Vec3 operator-(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
  friend Vec3 operator*(const T& s, const Vec3& a) { return {s * a.x, s * a.y, s * a.z}; }
};

using Vec3r = Vec3<double>;

// A texture coordinate (u, v).
struct Vec2r {
  double x{}, y{};
};

inline Vec3r cross(const Vec3r& a, const Vec3r& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double dot(const Vec3r& a, const Vec3r& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

// Unit vector along v, or the zero vector where v has no direction.
inline Vec3r normalized(const Vec3r& v) {
  const double len = std::sqrt(dot(v, v));
  if (!(len > 0)) return {0, 0, 0};
  const double inv = 1.0 / len;
  return {v.x * inv, v.y * inv, v.z * inv};
}

inline Vec3r to_vec3(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

}  // namespace fdtess
