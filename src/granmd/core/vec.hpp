#pragma once
// A vector of D = 2 or 3 doubles with named components, for the pair geometry and the forces
// (model/pair_law.hpp) and the per-particle force records of the pair loop. The operations
// spell out their components in a fixed order (x, then y, then z), so an expression written
// once gives in 2D exactly the arithmetic of the hand-written 2D code: same instructions, same
// bits. Units are those of what a vector holds.
#include <cstdint>

namespace granmd {

template <int D>
struct Vec;

template <>
struct Vec<2> {
  double x = 0.0, y = 0.0;
};

template <>
struct Vec<3> {
  double x = 0.0, y = 0.0, z = 0.0;
};

// s v
template <int D>
[[gnu::always_inline]] inline Vec<D> scaled(double s, const Vec<D>& v) {
  if constexpr (D == 2)
    return {s * v.x, s * v.y};
  else
    return {s * v.x, s * v.y, s * v.z};
}

// -v
template <int D>
[[gnu::always_inline]] inline Vec<D> negated(const Vec<D>& v) {
  if constexpr (D == 2)
    return {-v.x, -v.y};
  else
    return {-v.x, -v.y, -v.z};
}

// a + b, a - b
template <int D>
[[gnu::always_inline]] inline Vec<D> operator+(const Vec<D>& a, const Vec<D>& b) {
  if constexpr (D == 2)
    return {a.x + b.x, a.y + b.y};
  else
    return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <int D>
[[gnu::always_inline]] inline Vec<D>& operator+=(Vec<D>& a, const Vec<D>& b) {
  a = a + b;
  return a;
}

// a . b = a_x b_x + a_y b_y (+ a_z b_z), summed left to right.
template <int D>
[[gnu::always_inline]] inline double dot(const Vec<D>& a, const Vec<D>& b) {
  if constexpr (D == 2)
    return a.x * b.x + a.y * b.y;
  else
    return a.x * b.x + a.y * b.y + a.z * b.z;
}

// Whether any component is non-zero (v != 0).
template <int D>
[[gnu::always_inline]] inline bool nonzero(const Vec<D>& v) {
  if constexpr (D == 2)
    return v.x != 0.0 || v.y != 0.0;
  else
    return v.x != 0.0 || v.y != 0.0 || v.z != 0.0;
}

}  // namespace granmd
