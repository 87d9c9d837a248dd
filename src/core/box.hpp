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

// x rounded to the nearest integer, ties to even: the same value as std::nearbyint in the
// default rounding mode, for |x| < 2^51, without its library call (the build targets baseline
// x86-64, which has no rounding instruction). Adding 1.5 * 2^52 leaves no fraction bits.
inline double round_to_integer(double x) {
  constexpr double shift = 0x1.8p52;
  return (x + shift) - shift;
}

template <bool Periodic> inline void minimum_image(const Box& box, double& dx, double& dy) {
  if constexpr (Periodic) {
    dx -= box.lx * round_to_integer(dx / box.lx);
    dy -= box.ly * round_to_integer(dy / box.ly);
  }
}

// d less its nearest image l * round(d / l), the count from a product by inv_l = 1 / l rather
// than a quotient (for the pair loop and the neighbour search, which make many): the same count
// as minimum_image's wherever |d| is not within rounding of l / 2, in particular for every pair
// within a listing range (the box is larger than twice it, src/scene/model_params.cpp).
inline double nearest_image(double d, double l, double inv_l) {
  return d - l * round_to_integer(d * inv_l);
}

// Coordinate folded into [0, l).
inline double wrap(double x, double l) {
  double w = x - l * std::floor(x / l);
  return w >= l ? 0.0 : w;
}

} // namespace granudiff
