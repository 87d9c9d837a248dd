#include "integrators/euler_maruyama.hpp"
#include "integrators/cached_forces.hpp"
#include "src/core/threads.hpp"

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
  // Per disk and per pair, each on its own: threaded, the same bits on any thread count.
  const int n = state.size();
  const double decay = 1 - gamma * h;
  double* x = state.position.data();
  double* v = state.velocity.data();
  double* w = state.omega.data();
  const double* force = forces_.force.data();
  const double* torque = forces_.torque.data();
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (int i = 0; i < n; ++i) {
    for (int c = 2 * i; c < 2 * i + 2; ++c) {
      x[c] += h * v[c]; // first: the drift of x uses v^n
      v[c] = decay * v[c] + (force[c] * p.inv_mass[i]) * h;
    }
    w[i] += torque[i] * p.inv_inertia[i] * h;
  }
  if (agitation) add_kicks(*agitation, p, state.step, h, 1.0, state.velocity);
  const std::int64_t np = static_cast<std::int64_t>(state.history.size());
#pragma omp parallel for schedule(static) if (np >= kParallelMin)
  for (std::int64_t k = 0; k < np; ++k)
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
