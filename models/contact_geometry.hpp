#pragma once
// Geometry and relative motion of one touching pair, computed once and handed to every
// sub-model of the contact law.
//
// Conventions (README "Model"): n = (x_i - x_j) / |x_i - x_j| points from j to i;
// t = z x n = (-n_y, n_x); overlap delta = R_i + R_j - r > 0; lever arms from each centre to
// the contact point l_i = R_i - delta/2, l_j = R_j - delta/2 (so l_i + l_j = r and both arms end
// at the same point, which makes total angular momentum exact);
// v_n = (v_i - v_j) . n (negative on approach);
// slip velocity of i relative to j at the contact point v_t = (v_i - v_j) . t - (l_i w_i + l_j
// w_j).
#include "src/core/box.hpp"

#include <Eigen/Core>

namespace granudiff {

// The separation x_i - x_j of two disks, with the minimum image in a periodic box: the one
// place that computes it for models/ and integrators/.
struct Separation {
  double dx, dy;
  double r2() const { return dx * dx + dy * dy; }
};

template <bool Periodic>
inline Separation separation(const Box& box, const Eigen::Array2Xd& x, int i, int j) {
  Separation s{x(0, i) - x(0, j), x(1, i) - x(1, j)};
  minimum_image<Periodic>(box, s.dx, s.dy);
  return s;
}

// The same, periodicity read from the box at run time.
inline Separation separation(const Box& box, const Eigen::Array2Xd& x, int i, int j) {
  return box.periodic ? separation<true>(box, x, i, j) : separation<false>(box, x, i, j);
}

struct ContactGeometry {
  double r;          // centre distance
  double nx, ny;     // unit normal from j to i
  double delta;      // overlap
  double sqrt_delta; // delta^{1/2}, shared by the Hertz and Mindlin laws
  double li, lj;     // lever arms
  double vn;         // normal relative velocity
  double vt;         // slip velocity at the contact point
};

} // namespace granudiff
