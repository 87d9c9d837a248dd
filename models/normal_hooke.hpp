#pragma once
// Linear (Hooke) normal law for disks, contact.normal = "hooke": elastic normal force
// F_el = Kn delta (repulsive, along n on disk i), Kn in force/length, one Kn for every pair of
// radii (LAMMPS `pair granular` `hooke` with k_N = Kn).
//
// Its head-on impact (README "Stability"), m_eff x'' = -Kn x at relative normal speed v0, is a
// half period of the oscillator of angular frequency omega = sqrt(Kn / m_eff), the same at every
// overlap: delta_max = v0 / omega, t_c = pi / omega, whatever v0.
#include "models/contact_geometry.hpp"

#include <cmath>

namespace granudiff {

struct HookeNormal {
  double kn;
  double elastic(const ContactGeometry& g) const { return kn * g.delta; }
  // Its potential, (1/2) Kn delta^2.
  double energy(const ContactGeometry& g) const { return 0.5 * kn * g.delta * g.delta; }

  // The impact at relative normal speed v0 > 0 of reduced mass m_eff: deepest overlap, duration
  // and the angular frequency at its stiffest point (every point: the spring is linear).
  double impact_overlap(double m_eff, double v0) const { return v0 / impact_frequency(m_eff, v0); }
  double collision_time(double m_eff, double v0) const {
    return M_PI / impact_frequency(m_eff, v0);
  }
  double impact_frequency(double m_eff, double) const { return std::sqrt(kn / m_eff); }
  // The speed of the impact with the energy of normal speed vn at overlap delta:
  // (1/2) m_eff v0^2 = (1/2) m_eff vn^2 + (1/2) Kn delta^2.
  double impact_speed(double m_eff, double vn, double delta) const {
    return std::sqrt(vn * vn + kn * delta * delta / m_eff);
  }
  // The Kn at which an impact that reaches `overlap` would reach `target` (delta_max ~ Kn^{-1/2}).
  double stiffness_for_overlap(double overlap, double target) const {
    return kn * (overlap / target) * (overlap / target);
  }
};

} // namespace granudiff
