#include "integrators/verlet_kick.hpp"
#include "integrators/half_kick.hpp"

namespace granudiff {

namespace {

// Its registry row (integrators/stepper.hpp: StepperRow): traits (stepper_traits.hpp; the reasons
// in README "Steppers") and factory. Weak order 1: the kick after an exact decay biases <v^2> by
// ~gamma h and D by (gamma h / (1 - exp(-gamma h)))^2.
const StepperRow kRow{StepperKind::verlet,
                      {.stability_limit = 0.384,
                       .order = 2,
                       .symplectic = true,
                       .collision = {2.5, 1.0, 2.0},
                       .tangential = kHalfStepTangential,
                       .weak = {1, 1, 1, 1, 1}},
                      make_fixed_step<VerletKick>};

} // namespace

void VerletKick::advance(State& state, Model& model) {
  const double h = dt();
  Forces& forces = carried();
  const SkinCheck check = model.skin_check(state);
  const long beyond = half_kick_and_drift(state, model.particles(), forces, h, check);
  model.refresh_pairs_counted(state, beyond);
  evaluate(model, state, h, forces);
  commit_history(state, forces);
  if (model.agitation())
    half_kick_and_agitation(state, model.particles(), forces, h, *model.agitation());
  else
    half_kick(state, model.particles(), forces, h);
  state.time += h;
  ++state.step;
}

} // namespace granudiff
