#pragma once
// A contact law composed of value-type sub-models: ContactLaw<Normal, Damping, Tangential>.
// The normal force is computed first and handed to the tangential law as an argument; no
// sub-model reads another's fields.
#include "models/contact_geometry.hpp"
#include "models/tangential_mindlin.hpp"

#include <algorithm>

namespace granudiff {

struct PairForce {
  double fn;      // total normal force along n on disk i, clamped at >= 0
  double ft;      // tangential force along t on disk i
  double history; // projected tangential history
};

template <class Normal, class Damping, class Tangential> struct ContactLaw {
  Normal normal;
  Damping damping;
  Tangential tangential;
  static constexpr bool has_history = Tangential::has_history;
  static constexpr bool can_clamp = Damping::active; // elastic alone is never attractive

  // s_trial: history at the evaluation instant (stored value plus the stepper's increment).
  PairForce evaluate(const ContactGeometry& g, double s_trial) const {
    // An attractive total normal force (damping on fast separation) is clamped to zero:
    // disks do not stick, and friction never acts in an attractive end phase.
    const double fn = std::max(0.0, normal.elastic(g) + damping.force(g));
    const TangentialResult t = tangential.evaluate(g, s_trial, fn);
    return {fn, t.force, t.history};
  }

  // The normal force before the clamp (for event location): negative where it clamps.
  double unclamped_normal(const ContactGeometry& g) const {
    return normal.elastic(g) + damping.force(g);
  }
};

} // namespace granudiff
