#include "integrators/baoab.hpp"
#include "integrators/half_kick.hpp"

#include <cmath>

namespace granudiff {

void Baoab::advance(State& state, Model& model) {
  const Particles& p = model.particles();
  const auto& agitation = model.agitation();
  const double h = dt();
  Forces& forces = carried();
  half_kick(state, p, forces, h); // B
  if (agitation) {
    state.position += (0.5 * h) * state.velocity; // A
    drift_velocity_ = state.velocity;             // v_B
    const double decay = std::exp(-agitation->gamma * h);
    const double gh = agitation->gamma * h;
    const double c = std::sqrt(-std::expm1(-2 * gh) / (2 * gh));       // exact OU variance
    add_kicks(*agitation, p, state.step, h, c, state.velocity, decay); // O
    state.position += (0.5 * h) * state.velocity;                      // A
    drift_velocity_ = 0.5 * (drift_velocity_ + state.velocity);
    // The evaluation sees the drift velocity (history and velocity-dependent forces); the
    // state keeps v_O for the last B.
    state.velocity.swap(drift_velocity_);
    model.refresh_pairs(state);
    evaluate(model, state, h, forces);
    state.velocity.swap(drift_velocity_);
  } else {
    state.position += h * state.velocity; // A O A with O = identity
    model.refresh_pairs(state);
    evaluate(model, state, h, forces);
  }
  commit_history(state, forces);
  half_kick(state, p, forces, h); // B
  state.time += h;
  ++state.step;
}

} // namespace granudiff
