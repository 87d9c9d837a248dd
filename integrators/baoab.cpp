#include "integrators/baoab.hpp"
#include "integrators/cached_forces.hpp"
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
    const double c = std::sqrt(-std::expm1(-2 * gh) / (2 * gh));       // exact OU variance
    add_kicks(*agitation, p, state.step, h, c, state.velocity, decay); // O
    state.position += (0.5 * h) * state.velocity;                      // A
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

void Baoab::save(Archive& out) const {
  save_cache(out, "baoab.", forces_, primed_step_, evaluations_);
}

void Baoab::load(const Archive& in) {
  load_cache(in, "baoab.", forces_, primed_step_, evaluations_);
}

const Forces& Baoab::end_forces(const State& state, const Model& model) {
  return cached_end_forces(primed_step_ == state.step, forces_, fresh_, state, model);
}

} // namespace granudiff
