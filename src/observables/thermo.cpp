#include "src/observables/thermo.hpp"

namespace granudiff {

ThermoSample measure_thermo(const State& state, const Model& model, const Forces& forces) {
  const Particles& p = model.particles();
  const double n = state.size();
  const double mv2 = (state.velocity.colwise().squaredNorm() * p.mass.transpose()).sum();
  const double area = model.box().lx * model.box().ly;
  return {0.5 * mv2 / n, mv2 / (2 * area), forces.virial / (2 * area), 2.0 * forces.contacts / n};
}

} // namespace granudiff
