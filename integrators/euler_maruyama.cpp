#include "integrators/euler_maruyama.hpp"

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
  if (agitation) {
    const double amplitude = std::sqrt(agitation->Gamma * h);
    for (int i = 0; i < state.size(); ++i) {
      const auto r = agitation->unit_kick(state.step, i);
      state.velocity(0, i) += amplitude * p.inv_mass[i] * r[0];
      state.velocity(1, i) += amplitude * p.inv_mass[i] * r[1];
    }
  }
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

} // namespace granudiff
