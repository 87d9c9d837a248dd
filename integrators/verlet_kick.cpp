#include "integrators/verlet_kick.hpp"
#include "integrators/half_kick.hpp"

namespace granudiff {

void VerletKick::advance(State& state, Model& model) {
  const double h = dt();
  Forces& forces = carried();
  half_kick_and_drift(state, model.particles(), forces, h);
  model.refresh_pairs(state);
  evaluate(model, state, h, forces);
  commit_history(state, forces);
  half_kick(state, model.particles(), forces, h);
  if (model.agitation())
    apply_agitation(*model.agitation(), model.particles(), state.step, h, state.velocity);
  state.time += h;
  ++state.step;
}

} // namespace granudiff
