#include "integrators/baoab.hpp"
#include "integrators/half_kick.hpp"

#include <cmath>

namespace granudiff {

namespace {

// Its registry row (integrators/stepper.hpp: StepperRow): traits (stepper_traits.hpp; the reasons
// in README "Steppers") and factory. O is the exact OU step: D (gamma h / 2) coth(gamma h / 2);
// trap <x^2> exact, <v^2> (1 - (omega h)^2 / 4). Without agitation velocity Verlet.
const StepperRow kRow{StepperKind::baoab,
                      {.stability_limit = 0.384,
                       .order = 2,
                       .symplectic = true,
                       .collision = {2.5, 1.0, 1.0},
                       .tangential = kHalfStepTangential,
                       .weak = {0, 0, 2, 0, 2}},
                      make_fixed_step<Baoab>};

} // namespace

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
