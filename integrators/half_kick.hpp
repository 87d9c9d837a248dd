#pragma once
// The "B" half kick shared by the Verlet family (verlet, baoab, gjf):
//   v += (h/2) F / m,   w += (h/2) tau / I.
#include "models/model.hpp"
#include "src/core/particles.hpp"
#include "src/core/state.hpp"

namespace granudiff {

inline void half_kick(State& s, const Particles& p, const Forces& f, double h) {
  s.velocity += (f.force.rowwise() * p.inv_mass.transpose()) * (0.5 * h);
  s.omega += f.torque * p.inv_inertia * (0.5 * h);
}

} // namespace granudiff
