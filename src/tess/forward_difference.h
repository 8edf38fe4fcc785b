#pragma once
// Forward differencing of uniform cubic B-spline curves and bicubic patches (Bischoff, Kobbelt
// & Seidel 2000, as applied to Catmull-Clark regular patches). A cubic needs three additions
// per step, its quadratic derivative two.
//
// Templated on the scalar so that the Table 1 test can count operations. Convention that test
// relies on: start values are computed with binary operators (set-up), steps use only `+=`.
//
// Accuracy: start values come from the power-basis coefficients at step h = 1/size in double,
// so every start value is within a few ulps of exact. Each step then adds at most one rounding
// error per term; after n <= 2^12 steps the position error is below ~n * 2^-52 times the
// magnitude of the control points (about 1e-12 relative), far inside the 1e-6 bound the tests
// check. Float arithmetic would drift to ~n * 2^-23 = 5e-4 at depth 12, hence double.
#include "util/vec3.h"

namespace fdtess {

template <class T>
struct CubicFd {
  Vec3<T> f, d1, d2, d3;
  void step() {
    f += d1;
    d1 += d2;
    d2 += d3;
  }
};

template <class T>
struct QuadraticFd {
  Vec3<T> f, d1, d2;
  void step() {
    f += d1;
    d1 += d2;
  }
};

// Power-basis coefficients of the uniform cubic B-spline segment with control points p[0..3]:
// C(t) = c0 + c1 t + c2 t^2 + c3 t^3, t in [0, 1].
template <class T>
struct CubicCoefficients {
  Vec3<T> c0, c1, c2, c3;
};

template <class T>
CubicCoefficients<T> bspline_coefficients(const Vec3<T>* p) {
  const T sixth = T(1.0 / 6.0), half = T(0.5), two = T(2), three = T(3), four = T(4);
  return {sixth * (p[0] + four * p[1] + p[2]), half * (p[2] - p[0]),
          half * (p[0] - two * p[1] + p[2]), sixth * (three * (p[1] - p[2]) + p[3] - p[0])};
}

// The uniform cubic B-spline basis at t in [0, 1] and its derivative: C(t) = sum_b value[b] p[b]
// and C'(t) = sum_b slope[b] p[b], for a segment evaluated at one point rather than stepped.
constexpr void bspline_basis(double t, double value[4], double slope[4]) {
  const double s = 1 - t;
  value[0] = s * s * s / 6;
  value[1] = (3 * t * t * t - 6 * t * t + 4) / 6;
  value[2] = (-3 * t * t * t + 3 * t * t + 3 * t + 1) / 6;
  value[3] = t * t * t / 6;
  slope[0] = -s * s / 2;
  slope[1] = (3 * t * t - 4 * t) / 2;
  slope[2] = (-3 * t * t + 2 * t + 1) / 2;
  slope[3] = t * t / 2;
}

// Start values of C(t) at t = 0 with step h.
template <class T>
CubicFd<T> cubic_start(const CubicCoefficients<T>& c, T h) {
  const T h2 = h * h, h3 = h2 * h;
  const T two = T(2), six = T(6);
  return {c.c0, h * c.c1 + h2 * c.c2 + h3 * c.c3, (two * h2) * c.c2 + (six * h3) * c.c3, (six * h3) * c.c3};
}

// Start values of the derivative C'(t) = c1 + 2 c2 t + 3 c3 t^2 at t = 0 with step h.
template <class T>
QuadraticFd<T> derivative_start(const CubicCoefficients<T>& c, T h) {
  const T h2 = h * h;
  const T two = T(2), three = T(3), six = T(6);
  return {c.c1, (two * h) * c.c2 + (three * h2) * c.c3, (six * h2) * c.c3};
}

}  // namespace fdtess
