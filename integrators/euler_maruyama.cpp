#include "integrators/euler_maruyama.hpp"
#include "integrators/cached_forces.hpp"

#include <cmath>

namespace granudiff {

void EulerMaruyama::step(State& state, Model& model) {
  const Particles& p = model.particles();
  const auto& agitation = model.agitation();
  const double h = dt_;
  if (primed_step_ != state.step || forces_.force.cols() != state.size()) {
    model.refresh_pairs(state);
    model.evaluate(state, 0.0, forces_);
    ++evaluations_;
    commit_history(state, forces_); // the stored history, projected at the current geometry
  }

  const double gamma = agitation ? agitation->gamma : 0.0;
  state.position += h * state.velocity; // first: the drift of x uses v^n
  state.velocity =
      (1 - gamma * h) * state.velocity + (forces_.force.rowwise() * p.inv_mass.transpose()) * h;
  state.omega += forces_.torque * p.inv_inertia * h;
  if (agitation) add_kicks(*agitation, p, state.step, h, 1.0, state.velocity);
  for (std::size_t k = 0; k < state.history.size(); ++k)
    state.history[k] += h * forces_.slip_rate[k];
  state.time += h;
  ++state.step;

  // Step boundary: the list may be refreshed here; this evaluation projects s^{n+1} on the cap
  // of the new geometry and is the drift of the next step.
  model.refresh_pairs(state);
  model.evaluate(state, 0.0, forces_);
  ++evaluations_;
  commit_history(state, forces_);
  primed_step_ = state.step;
}

void EulerMaruyama::save(Archive& out) const {
  save_cache(out, "euler.", forces_, primed_step_, evaluations_);
}

void EulerMaruyama::load(const Archive& in) {
  load_cache(in, "euler.", forces_, primed_step_, evaluations_);
}

const Forces& EulerMaruyama::end_forces(const State& state, const Model& model) {
  return cached_end_forces(primed_step_ == state.step, forces_, fresh_, state, model);
}

} // namespace granudiff
