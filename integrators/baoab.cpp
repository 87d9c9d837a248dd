#include "integrators/baoab.hpp"
#include "integrators/half_kick.hpp"

#include <cmath>

namespace granudiff {

void Baoab::step(State& state, Model& model) {
  const Particles& p = model.particles();
  const auto& agitation = model.agitation();
  const double h = dt_;
  if (primed_step_ != state.step || forces_.force.cols() != state.size()) {
    model.refresh_pairs(state);
    model.evaluate(state, 0.0, forces_);
    ++evaluations_;
  }

  half_kick(state, p, forces_, h); // B
  if (agitation) {
    state.position += (0.5 * h) * state.velocity; // A
    drift_velocity_ = state.velocity;             // v_B
    const double decay = std::exp(-agitation->gamma * h);
    const double gh = agitation->gamma * h;
    const double c = std::sqrt(-std::expm1(-2 * gh) / (2 * gh)); // exact OU variance
    const double amplitude = c * std::sqrt(agitation->Gamma * h);
    for (int i = 0; i < state.size(); ++i) { // O
      const auto r = agitation->unit_kick(state.step, i);
      state.velocity(0, i) = decay * state.velocity(0, i) + amplitude * p.inv_mass[i] * r[0];
      state.velocity(1, i) = decay * state.velocity(1, i) + amplitude * p.inv_mass[i] * r[1];
    }
    state.position += (0.5 * h) * state.velocity; // A
    drift_velocity_ = 0.5 * (drift_velocity_ + state.velocity);
    // The evaluation sees the drift velocity (history and velocity-dependent forces); the
    // state keeps v_O for the last B.
    state.velocity.swap(drift_velocity_);
    model.refresh_pairs(state);
    model.evaluate(state, h, forces_);
    state.velocity.swap(drift_velocity_);
  } else {
    state.position += h * state.velocity; // A O A with O = identity
    model.refresh_pairs(state);
    model.evaluate(state, h, forces_);
  }
  ++evaluations_;
  commit_history(state, forces_);
  half_kick(state, p, forces_, h); // B
  state.time += h;
  ++state.step;
  primed_step_ = state.step;
}

} // namespace granudiff
