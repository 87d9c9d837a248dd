#include "integrators/arkode_stepper.hpp"
#include "integrators/baoab.hpp"
#include "integrators/euler_maruyama.hpp"
#include "integrators/gjf.hpp"
#include "integrators/stepper.hpp"
#include "integrators/stochastic_heun.hpp"
#include "integrators/verlet_kick.hpp"

#include <stdexcept>

namespace granudiff {

namespace {

using Factory = std::unique_ptr<Stepper> (*)(const StepperOptions&);

struct Row {
  StepperTraits traits;
  Factory make;
};

template <class FixedStep> std::unique_ptr<Stepper> fixed_step(const StepperOptions& o) {
  return std::make_unique<FixedStep>(o.dt);
}

// verlet, baoab and gjf (Verlet bit for bit without agitation): the slip rate from half-step
// velocities makes them first order asymptotically. Measured (test_stepper_deterministic):
// sticking local slopes 1.9 over dt = 2.56e-4 .. 3.2e-5, falling to 0.96 .. 1.00 over
// dt = 2e-6 .. 2.5e-7 (asserted there); sliding slopes erratic (6.8 .. 0.9) down to the
// reference's floor (~1e-9) at dt ~ 4e-6.
constexpr TangentialOrder kHalfStep{
    1, false,
    "sliding: errors erratic (pre-asymptotic slopes 6.8 .. 0.9) down to the reference's floor: "
    "only convergence is asserted",
    true};

// One row per stepper: its traits (integrators/stepper_traits.hpp, the reasons in README
// "Steppers") and its factory.
const Row& row(StepperKind kind) {
  switch (kind) {
  case StepperKind::verlet: {
    // Weak order 1: the kick after an exact decay biases <v^2> by ~gamma h and D by
    // (gamma h / (1 - exp(-gamma h)))^2.
    static const Row r{{.stability_limit = 0.384,
                        .order = 2,
                        .symplectic = true,
                        .collision = {2.5, 1.0, 2.0},
                        .tangential = kHalfStep,
                        .weak = {1, 1, 1, 1, 1}},
                       fixed_step<VerletKick>};
    return r;
  }
  case StepperKind::heun: {
    // On the elastic restitution its leading terms partly cancel and the local slopes rise
    // from 3.1 to 4.4 over t_c/32 .. t_c/512: only its order 2 is asserted, as a lower bound.
    static const Row r{{.stability_limit = 0.123,
                        .order = 2,
                        .symplectic = false,
                        .collision = {2.0, 1.0, 2.0, true},
                        .tangential = {1.7, true},
                        .weak = {2, 2, 0, 2, 2}},
                       fixed_step<StochasticHeun>};
    return r;
  }
  case StepperKind::euler: {
    static const Row r{{.stability_limit = 0.00546,
                        .order = 1,
                        .symplectic = false,
                        .collision = {1.0, 1.0, 1.0},
                        .tangential = {1, false},
                        .weak = {1, 1, 0, 1, 1}},
                       fixed_step<EulerMaruyama>};
    return r;
  }
  case StepperKind::baoab: {
    // O is the exact OU step: D (gamma h / 2) coth(gamma h / 2); trap <x^2> exact, <v^2>
    // (1 - (omega h)^2 / 4). Without agitation velocity Verlet.
    static const Row r{{.stability_limit = 0.384,
                        .order = 2,
                        .symplectic = true,
                        .collision = {2.5, 1.0, 1.0},
                        .tangential = kHalfStep,
                        .weak = {0, 0, 2, 0, 2}},
                       fixed_step<Baoab>};
    return r;
  }
  case StepperKind::gjf: {
    // D and trap <x^2> exact. Without agitation Stoermer-Verlet.
    static const Row r{{.stability_limit = 0.384,
                        .order = 2,
                        .symplectic = true,
                        .collision = {2.5, 1.0, 1.0},
                        .tangential = kHalfStep,
                        .weak = {0, 2, 0, 0, 2}},
                       fixed_step<GronbechJensenFarago>};
    return r;
  }
  case StepperKind::arkode: {
    // Fixed step, the default table (dormand-prince, 5). Root restarts in two-disk scenes, so
    // collisions converge as dt^{5/2} (the Hertz tau^{3/2}; tangential measured 2.1 sticking,
    // 3.0 sliding). Weak order 1 with the default lie splitting; D exact; the trap <x^2> error
    // is O(h^4), below the test's standard errors.
    static const Row r{
        {.stability_limit = 0.901,
         .order = static_cast<double>(arkode_table_order(StepperOptions{}.table)),
         .symplectic = false,
         .collision = {2.5, 2.5, 2.5},
         .tangential = {1.7, true},
         .weak = {1, 1, 0, kWeakUnresolved, 1,
                  "trap <x^2> error O(h^4), at most 2.7e-5, below the standard errors (1e-4)"}},
        make_arkode_stepper};
    return r;
  }
  }
  throw std::logic_error("stepper registry: no row for stepper kind " +
                         std::to_string(static_cast<int>(kind)));
}

} // namespace

std::unique_ptr<Stepper> make_stepper(const StepperOptions& o) {
  return row(o.stepper).make(o);
}

const StepperTraits& stepper_traits(StepperKind kind) {
  return row(kind).traits;
}

} // namespace granudiff
