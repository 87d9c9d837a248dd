#include "integrators/gjf.hpp"
#include "integrators/half_kick.hpp"

namespace granudiff {

namespace {

// Its registry row (integrators/stepper.hpp: StepperRow): traits (stepper_traits.hpp; the reasons
// in README "Steppers") and factory. D and trap <x^2> exact. Without agitation Stoermer-Verlet.
const StepperRow kRow{StepperKind::gjf,
                      {.stability_limit = 0.384,
                       .order = 2,
                       .symplectic = true,
                       .collision = {2.5, 1.0, 1.0},
                       .tangential = kHalfStepTangential,
                       .weak = {0, 2, 0, 0, 2}},
                      make_fixed_step<GronbechJensenFarago>};

} // namespace

void GronbechJensenFarago::advance(State& state, Model& model) {
  const Particles& p = model.particles();
  const auto& agitation = model.agitation();
  const double h = dt();
  Forces& forces = carried();
  half_kick(state, p, forces, h); // velocity: v + (h/(2m)) F, spins: w^{n+1/2}
  double a = 1, b = 1;
  if (agitation) {
    const double g = 0.5 * agitation->gamma * h;
    a = (1 - g) / (1 + g);
    b = 1 / (1 + g);
    half_ = state.velocity;
    set_impulses(*agitation, p, state.step, h, impulse_);
    // The drift velocity vbar = b (v + (h/(2m)) F + beta / (2m)).
    state.velocity = b * (half_ + (impulse_.rowwise() * p.inv_mass.transpose()) * 0.5);
  }
  state.position += h * state.velocity;
  model.refresh_pairs(state);
  evaluate(model, state, h, forces); // at (x^{n+1}, vbar, w^{n+1/2}), history advanced by h v_t
  commit_history(state, forces);
  if (agitation) // v^{n+1} = a (v + (h/(2m)) F^n) + (h/(2m)) F^{n+1} + (b/m) beta
    state.velocity = a * half_ + (impulse_.rowwise() * p.inv_mass.transpose()) * b;
  half_kick(state, p, forces, h);
  state.time += h;
  ++state.step;
}

} // namespace granudiff
