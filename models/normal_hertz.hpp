#pragma once
// Hertz normal law for disks: elastic normal force F_el = Kn delta^{3/2} (repulsive, along n on
// disk i). Kn includes all material and size factors (the seed's convention: one Kn for every
// pair of radii; LAMMPS's k_N equals Kn / sqrt(R_eff)).
//
// Its head-on impact (README "Stability"), m_eff x'' = -Kn x^{3/2} at relative normal speed v0:
// energy, (1/2) m_eff v0^2 = (2/5) Kn delta_max^{5/2}, gives delta_max = (5 m_eff v0^2 /
// (4 Kn))^{2/5}; the contact lasts t_c = 2 (delta_max / v0) int_0^1 du / sqrt(1 - u^{5/2}) =
// 2 sqrt(pi) Gamma(7/5) / Gamma(9/10) delta_max / v0 = 2.943275 delta_max / v0; its stiffest
// point, dF/dx = (3/2) Kn delta_max^{1/2}, has omega_max = sqrt(1.5 Kn delta_max^{1/2} / m_eff).
#include "models/contact_geometry.hpp"

#include <cmath>

namespace granudiff {

struct HertzNormal {
  // t_c / (delta_max / v0), the collision time in units of delta_max / v0 (derived above).
  static constexpr double kTimeFactor = 2.943275;

  double kn;
  double elastic(const ContactGeometry& g) const { return kn * g.delta * g.sqrt_delta; }
  // Its potential, (2/5) Kn delta^{5/2}.
  double energy(const ContactGeometry& g) const {
    return 0.4 * kn * g.delta * g.delta * g.sqrt_delta;
  }

  // The impact at relative normal speed v0 > 0 of reduced mass m_eff: deepest overlap, duration
  // and the angular frequency at its stiffest point.
  double impact_overlap(double m_eff, double v0) const {
    return std::pow(5.0 * m_eff * v0 * v0 / (4.0 * kn), 0.4);
  }
  double collision_time(double m_eff, double v0) const {
    return kTimeFactor * impact_overlap(m_eff, v0) / v0;
  }
  double impact_frequency(double m_eff, double v0) const {
    return std::sqrt(1.5 * kn * std::sqrt(impact_overlap(m_eff, v0)) / m_eff);
  }
  // The speed of the impact with the energy of normal speed vn at overlap delta:
  // (1/2) m_eff v0^2 = (1/2) m_eff vn^2 + (2/5) Kn delta^{5/2}.
  double impact_speed(double m_eff, double vn, double delta) const {
    return std::sqrt(vn * vn + 0.8 * kn * std::pow(delta, 2.5) / m_eff);
  }
  // The Kn at which an impact that reaches `overlap` would reach `target` (delta_max ~ Kn^{-2/5}).
  double stiffness_for_overlap(double overlap, double target) const {
    return kn * std::pow(overlap / target, 2.5);
  }
};

} // namespace granudiff
