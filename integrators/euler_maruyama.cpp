#include "integrators/euler_maruyama.hpp"
#include "src/core/threads.hpp"

namespace granudiff {

namespace {

// Its registry row (integrators/stepper.hpp: StepperRow): traits (stepper_traits.hpp; the reasons
// in README "Steppers") and factory.
const StepperRow kRow{StepperKind::euler,
                      {.stability_limit = 0.00546,
                       .order = 1,
                       .symplectic = false,
                       .collision = {1.0, 1.0, 1.0},
                       .tangential = {1, false},
                       .weak = {1, 1, 0, 1, 1}},
                      make_fixed_step<EulerMaruyama>};

} // namespace

void EulerMaruyama::advance(State& state, Model& model) {
  const Particles& p = model.particles();
  const auto& agitation = model.agitation();
  const double h = dt();
  Forces& forces = carried();
  const double gamma = agitation ? agitation->gamma : 0.0;
  // Per disk and per pair, each on its own: threaded, the same bits on any thread count.
  const int n = state.size();
  const double decay = 1 - gamma * h;
  double* x = state.position.data();
  double* v = state.velocity.data();
  double* w = state.omega.data();
  const double* force = forces.force.data();
  const double* torque = forces.torque.data();
  parallel_for(n, [&](int i) {
    for (int c = 2 * i; c < 2 * i + 2; ++c) {
      x[c] += h * v[c]; // first: the drift of x uses v^n
      v[c] = decay * v[c] + (force[c] * p.inv_mass[i]) * h;
    }
    w[i] += torque[i] * p.inv_inertia[i] * h;
  });
  if (agitation) add_kicks(*agitation, p, state.step, h, 1.0, state.velocity);
  const std::int64_t np = static_cast<std::int64_t>(state.history.size());
  parallel_for(np, [&](std::int64_t k) { state.history[k] += h * forces.slip_rate[k]; });
  state.time += h;
  ++state.step;

  // Step boundary: the list may be refreshed here; this evaluation projects s^{n+1} on the cap
  // of the new geometry and is the drift of the next step.
  model.refresh_pairs(state);
  evaluate(model, state, 0.0, forces);
  commit_history(state, forces);
}

} // namespace granudiff
