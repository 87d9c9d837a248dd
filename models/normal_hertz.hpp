#pragma once
// Hertz normal law for disks: elastic normal force F_el = Kn delta^{3/2} (repulsive, along n on
// disk i). Kn includes all material and size factors (the seed's convention: one Kn for every
// pair of radii; LAMMPS's k_N equals Kn / sqrt(R_eff)).
#include "models/contact_geometry.hpp"

namespace granudiff {

struct HertzNormal {
  double kn;
  double elastic(const ContactGeometry& g) const { return kn * g.delta * g.sqrt_delta; }
  // Its potential, (2/5) Kn delta^{5/2}.
  double energy(const ContactGeometry& g) const {
    return 0.4 * kn * g.delta * g.delta * g.sqrt_delta;
  }
};

} // namespace granudiff
