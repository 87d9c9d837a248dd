#include "integrators/verlet_kick.hpp"

namespace granudiff {

namespace {
void half_kick(State& s, const Model& m, const Forces& f, double h) {
  const Particles& p = m.particles();
  s.velocity += (f.force.rowwise() * p.inv_mass.transpose()) * (0.5 * h);
  s.omega += f.torque * p.inv_inertia * (0.5 * h);
}
} // namespace

void VerletKick::step(State& state, Model& model) {
  if (primed_step_ != state.step) { // first step, or the state was replaced
    model.refresh_pairs(state);
    model.evaluate(state, 0.0, forces_);
    ++evaluations_;
  }
  half_kick(state, model, forces_, dt_);
  state.position += dt_ * state.velocity;
  model.refresh_pairs(state);
  model.evaluate(state, dt_, forces_);
  ++evaluations_;
  commit_history(state, forces_);
  half_kick(state, model, forces_, dt_);
  if (model.agitation())
    apply_agitation(*model.agitation(), model.particles(), state.step, dt_, state.velocity);
  state.time += dt_;
  ++state.step;
  primed_step_ = state.step;
}

} // namespace granudiff
