#include "integrators/euler_maruyama.hpp"
#include "src/core/pair_index.hpp"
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
  // Per disk and per pair, each on its own: threaded on the pair loop's owners of the disks
  // (src/core/pair_index.hpp), the same bits on any thread count. Restrict pointers and the
  // components written out let the compiler vectorise (studies/bench/PROFILE.md, "Round seven").
  const int n = state.size();
  const double decay = 1 - gamma * h;
  {
    double* __restrict x = state.position.data();
    double* __restrict v = state.velocity.data();
    double* __restrict w = state.omega.data();
    const double* __restrict force = forces.force.data();
    const double* __restrict torque = forces.torque.data();
    const double* __restrict inv_mass = p.inv_mass.data();
    const double* __restrict inv_inertia = p.inv_inertia.data();
    for_owned_disks(forces.ranges, n, [=](int first, int last) {
      for (int i = first; i < last; ++i) {
        x[2 * i] += h * v[2 * i]; // first: the drift of x uses v^n
        x[2 * i + 1] += h * v[2 * i + 1];
        v[2 * i] = decay * v[2 * i] + (force[2 * i] * inv_mass[i]) * h;
        v[2 * i + 1] = decay * v[2 * i + 1] + (force[2 * i + 1] * inv_mass[i]) * h;
      }
      for (int i = first; i < last; ++i)
        w[i] += torque[i] * inv_inertia[i] * h;
    });
  }
  if (agitation) add_kicks(*agitation, p, state.step, h, 1.0, state.velocity, 1.0, &forces.ranges);
  {
    double* __restrict s = state.history.data();
    const double* __restrict rate = forces.slip_rate.data();
    parallel_for(static_cast<std::int64_t>(state.history.size()),
                 [=](std::int64_t k) { s[k] += h * rate[k]; });
  }
  state.time += h;
  ++state.step;

  // Step boundary: the list may be refreshed here; this evaluation projects s^{n+1} on the cap
  // of the new geometry and is the drift of the next step.
  model.refresh_pairs(state);
  evaluate(model, state, 0.0, forces);
  commit_history(state, forces);
}

} // namespace granudiff
