#pragma once
// Where each stepper breaks, as a fraction of the Hertz collision time (README "Stability").
//
// Hertz head-on impact, m_eff x'' = -Kn x^{3/2} (x the overlap, m_eff = m_i m_j / (m_i + m_j)),
// at relative normal speed v0. Energy, (1/2) m_eff v0^2 = (2/5) Kn delta_max^{5/2}, gives
//   delta_max = (5 m_eff v0^2 / (4 Kn))^{2/5},
// and the contact lasts t_c = 2 int_0^delta_max dx / sqrt(v0^2 - (4 Kn / (5 m_eff)) x^{5/2})
//   = 2 (delta_max / v0) int_0^1 du / sqrt(1 - u^{5/2})
//   = 2 sqrt(pi) Gamma(7/5) / Gamma(9/10) delta_max / v0 = 2.943275 delta_max / v0
//   = 3.2180 (m_eff / Kn)^{2/5} v0^{-1/5}          (0.0185 at Kn = 2e5, m_eff = 0.5, v0 = 1).
// The stiffest point of the contact, dF/dx = (3/2) Kn delta_max^{1/2}, has
// omega_max = sqrt(1.5 Kn delta_max^{1/2} / m_eff), and the linear Verlet limit 2 / omega_max is
// 2 sqrt(0.8 / 1.5) / 2.94321 = 0.4963 t_c at any v0 (Kn and m_eff cancel).
//
// Each stepper's largest stable dt / t_c is its registry row's stability_limit
// (integrators/stepper_traits.hpp), measured by `studies/stability/run` on repeated head-on
// two-disk impacts (periodic box), where "unstable" is exit status 3 of a run (non-finite
// values, an overlap above 20% of R_i + R_j, or the total energy of a scene without energy input
// grown past kEnergyGrowth times its start); heun's and euler's (they gain energy at every
// impact) are for the study's 3 time units (~13 impacts). The run layer suggests
// kSuggestedFraction of the limit, lowered by damping_factor (src/run/stability.cpp).
#include <cmath>

namespace granudiff {

// t_c / (delta_max / v0), the Hertz collision time in units of delta_max / v0 (derived above).
constexpr double kHertzTimeFactor = 2.943275;

inline double hertz_max_overlap(double kn, double m_eff, double v0) {
  return std::pow(5.0 * m_eff * v0 * v0 / (4.0 * kn), 0.4);
}

inline double hertz_collision_time(double kn, double m_eff, double v0) {
  return kHertzTimeFactor * hertz_max_overlap(kn, m_eff, v0) / v0;
}

// A scene without energy input whose total energy exceeds this factor times its starting value
// gains energy numerically (the bounded oscillation of a stable stepper stays far below it).
constexpr double kEnergyGrowth = 4.0;

// The suggestion after an unstable run: this fraction of the measured limit. At 0.5 x verlet's
// limit the energy of repeated elastic impacts random-walks by tens of per cent (the error of a
// 4-step impact depends on where in a step contact begins); at 0.25 it stays within a per cent
// (tests/test_stability.cpp).
constexpr double kSuggestedFraction = 0.25;

// Linear damped Verlet is stable for omega h < 2 (sqrt(1 + zeta^2) - zeta): the factor by which
// normal damping (ratio zeta at the stiffest point of the impact) lowers the undamped limit.
inline double damping_factor(double gamma_n, double kn, double m_eff, double v0) {
  const double omega = std::sqrt(1.5 * kn * std::sqrt(hertz_max_overlap(kn, m_eff, v0)) / m_eff);
  const double zeta = gamma_n / (2 * m_eff * omega);
  return std::sqrt(1 + zeta * zeta) - zeta;
}

} // namespace granudiff
