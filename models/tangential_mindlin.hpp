#pragma once
// Mindlin tangential law with a Coulomb cap, for disks.
//   history  s: signed tangential displacement along t, ds/dt = v_t (slip velocity of the contact
//               points, spins included); s = 0 at first contact and after separation.
//   force    F_t = -Kt delta^{1/2} s  (along t, on disk i; -F_t t on disk j).
//   cap      |F_t| <= mu F_n with F_n the TOTAL normal force (elastic plus damping), already
//            clamped at >= 0. When a trial s would exceed the cap it is projected back:
//            s = sgn(s) mu F_n / (Kt delta^{1/2}), so the force sits on the cap and the stored
//            history is the projected one.
#include "models/contact_geometry.hpp"

#include <cmath>

namespace granudiff {

struct TangentialResult {
  double force;   // F_t along t on disk i
  double history; // projected history after this evaluation
};

struct MindlinCoulomb {
  double kt, mu;
  static constexpr bool has_history = true;

  // s_trial: the history advanced to the evaluation instant; fn: clamped total normal force.
  TangentialResult evaluate(const ContactGeometry& g, double s_trial, double fn) const {
    const double stiffness = kt * g.sqrt_delta;
    const double cap = mu * fn;
    // Both branches computed and one selected, so the pair loop vectorises (no branch).
    const double capped = std::copysign(cap / stiffness, s_trial);
    s_trial = stiffness * std::abs(s_trial) > cap ? capped : s_trial;
    return {-stiffness * s_trial, s_trial};
  }
  // The spring's energy at fixed overlap, (1/2) Kt delta^{1/2} s^2, for history s.
  double energy(const ContactGeometry& g, double s) const {
    return 0.5 * kt * g.sqrt_delta * s * s;
  }
};

// mu = 0 or kt = 0: no tangential force and no history table.
struct Frictionless {
  static constexpr bool has_history = false;
  TangentialResult evaluate(const ContactGeometry&, double, double) const { return {0.0, 0.0}; }
  double energy(const ContactGeometry&, double) const { return 0.0; }
};

} // namespace granudiff
