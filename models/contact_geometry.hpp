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
namespace granudiff {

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
