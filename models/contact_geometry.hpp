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
#include <cmath>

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

// The one place that turns a pair's separation into its contact geometry, for the pair loop,
// the energy, the event functions and the stability check: the geometry of disks of radii
// summing to `reach` at separation (dx, dy), r2 = dx^2 + dy^2 > 0: r, n and delta = reach - r
// (negative: the gap). sqrt_delta, the velocities and the lever arms are left unset.
// Every field is set one by one (the unset ones to 0), with no block initialisation of the
// struct, so that the vectorised pair loop keeps the fields in registers.
inline ContactGeometry pair_geometry(double dx, double dy, double r2, double reach) {
  ContactGeometry g;
  g.r = std::sqrt(r2);
  const double inv_r = 1 / g.r;
  g.nx = dx * inv_r;
  g.ny = dy * inv_r;
  g.delta = reach - g.r;
  g.sqrt_delta = g.li = g.lj = g.vn = g.vt = 0;
  return g;
}

// The normal rate v_n = (v_i - v_j) . n of `g`, from the velocity difference (dvx, dvy).
inline void set_normal_rate(ContactGeometry& g, double dvx, double dvy) {
  g.vn = dvx * g.nx + dvy * g.ny;
}

// The lever arms l = R - delta/2 of disks of radii ri, rj and the slip velocity v_t at the
// contact point for their spins wi, wj (conventions above).
inline void set_slip(ContactGeometry& g, double ri, double rj, double dvx, double dvy, double wi,
                     double wj) {
  g.li = ri - 0.5 * g.delta;
  g.lj = rj - 0.5 * g.delta;
  g.vt = (-dvx * g.ny + dvy * g.nx) - (g.li * wi + g.lj * wj);
}

} // namespace granudiff
