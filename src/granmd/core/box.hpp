#pragma once
// Periodic square box [0, L)^2, or cube [0, L)^3 in 3D, in reduced units (lengths in R1).
#include <cmath>
#include <cstdint>

namespace granmd {

struct Box {
  double length = 0.0;  // side L
  double inv_length = 0.0;

  Box() = default;
  explicit Box(double side) : length(side), inv_length(1.0 / side) {}

  double area() const { return length * length; }
  double volume() const { return length * length * length; }
  // The box's measure in d dimensions: L^2 (area) or L^3 (volume).
  double measure(int d) const { return d == 3 ? volume() : area(); }

  // Minimum-image separation component: d in (-L/2, L/2].
  double minimum_image(double d) const { return d - length * std::nearbyint(d * inv_length); }

  // Position folded back into [0, L).
  double wrap(double x) const {
    x -= length * std::floor(x * inv_length);
    // Guard the x = -tiny case that floors to L. Both values are computed and one selected:
    // no conditional arithmetic, so the drift loop vectorises.
    const double folded = x - length;
    return x >= length ? folded : x;
  }

  // The same fold, also returning in `image` how many box lengths it took off: x equals
  // wrap(x) + image L up to rounding (the readers keep the images of unwrapped input this way).
  // |x| must be below 2^31 L.
  double wrap(double x, std::int32_t& image) const {
    double shift = std::floor(x * inv_length);
    double folded = x - length * shift;
    if (folded >= length) {
      folded -= length;
      shift += 1.0;
    }
    image = static_cast<std::int32_t>(shift);
    return folded;
  }
};

}  // namespace granmd
