#include "integrators/verlet_kick.hpp"
#include "integrators/cached_forces.hpp"
#include "integrators/half_kick.hpp"

namespace granudiff {

void VerletKick::step(State& state, Model& model) {
  if (primed_step_ != state.step) { // first step, or the state was replaced
    model.refresh_pairs(state);
    model.evaluate(state, 0.0, forces_);
    ++evaluations_;
  }
  half_kick_and_drift(state, model.particles(), forces_, dt_);
  model.refresh_pairs(state);
  model.evaluate(state, dt_, forces_);
  ++evaluations_;
  commit_history(state, forces_);
  half_kick(state, model.particles(), forces_, dt_);
  if (model.agitation())
    apply_agitation(*model.agitation(), model.particles(), state.step, dt_, state.velocity);
  state.time += dt_;
  ++state.step;
  primed_step_ = state.step;
}

void VerletKick::save(Archive& out) const {
  save_cache(out, "verlet.", forces_, primed_step_, evaluations_);
}

void VerletKick::load(const Archive& in) {
  load_cache(in, "verlet.", forces_, primed_step_, evaluations_);
}

const Forces& VerletKick::end_forces(const State& state, const Model& model) {
  return cached_end_forces(primed_step_ == state.step, forces_, fresh_, state, model);
}

} // namespace granudiff
