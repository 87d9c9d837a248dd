#pragma once
// Per-disk constants (radius, mass, moment of inertia), fixed for a run.
// Convention: disks 0 .. n/2-1 are small (radii[0]), disks n/2 .. n-1 are large (radii[1]);
// all have mass m and moment of inertia I = m R^2 / 2 (uniform disk).
#include <Eigen/Core>

namespace granudiff {

struct Particles {
  Eigen::ArrayXd radius;
  Eigen::ArrayXd mass;
  Eigen::ArrayXd inv_mass;
  Eigen::ArrayXd inv_inertia;

  int size() const { return static_cast<int>(radius.size()); }

  static Particles binary(int n, double r_small, double r_large, double m) {
    Particles p;
    p.radius.resize(n);
    for (int i = 0; i < n; ++i)
      p.radius[i] = i < n / 2 ? r_small : r_large;
    p.mass = Eigen::ArrayXd::Constant(n, m);
    p.inv_mass = 1.0 / p.mass;
    p.inv_inertia = 2.0 / (p.mass * p.radius.square());
    return p;
  }
};

} // namespace granudiff
