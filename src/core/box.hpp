#pragma once
// Rectangular box [0, lx) x [0, ly). Positions are stored unwrapped; separations use the
// minimum image when the box is periodic. Periodic is a template parameter so that the pair
// loop of an open scene carries no wrap code.
#include <cmath>

namespace granudiff {

struct Box {
  double lx = 0, ly = 0;
  bool periodic = true;
};

template <bool Periodic> inline void minimum_image(const Box& box, double& dx, double& dy) {
  if constexpr (Periodic) {
    dx -= box.lx * std::nearbyint(dx / box.lx);
    dy -= box.ly * std::nearbyint(dy / box.ly);
  }
}

// Coordinate folded into [0, l).
inline double wrap(double x, double l) {
  double w = x - l * std::floor(x / l);
  return w >= l ? 0.0 : w;
}

} // namespace granudiff
