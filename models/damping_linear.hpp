#pragma once
// Normal damping along the line of centres: F_d = -gamma_n v_n on disk i (v_n < 0 on approach,
// so the damping repels on approach and attracts on separation, giving restitution e < 1).
// The seed prints -gamma_n |v_n|; that form is time-symmetric and gives e = 1 exactly, so it is
// not offered (README "Slips in the seed").
#include "models/contact_geometry.hpp"

#include <cmath>

namespace granudiff {

struct LinearDamping {
  static constexpr bool active = true; // can pull, so the total normal force can clamp at 0
  double gamma_n;
  double force(const ContactGeometry& g) const { return -gamma_n * g.vn; }
  // Linear damped Verlet is stable for omega h < 2 (sqrt(1 + zeta^2) - zeta): the factor by
  // which this damping (ratio zeta at angular frequency omega) lowers the undamped limit.
  double stability_factor(double m_eff, double omega) const {
    const double zeta = gamma_n / (2 * m_eff * omega);
    return std::sqrt(1 + zeta * zeta) - zeta;
  }
};

// gamma_n = 0: the pair loop carries no damping term at all.
struct NoDamping {
  static constexpr bool active = false;
  double force(const ContactGeometry&) const { return 0.0; }
  double stability_factor(double, double) const { return 1.0; }
};

} // namespace granudiff
