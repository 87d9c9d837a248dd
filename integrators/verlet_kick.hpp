#pragma once
// Velocity Verlet with kicks (stepper "verlet", the default). One step of size h, F^n the
// carried evaluation:
//   v^{n+1/2} = v^n + (h/2) F^n / m,  w^{n+1/2} = w^n + (h/2) tau^n / I,  x^{n+1} = x^n + h
//   v^{n+1/2} F^{n+1}, tau^{n+1}, s^{n+1} at (x^{n+1}, v^{n+1/2}, w^{n+1/2}), history advanced by h
//   v_t v' = v^{n+1/2} + (h/2) F^{n+1} / m,  w^{n+1} = w^{n+1/2} + (h/2) tau^{n+1} / I v^{n+1} =
//   exp(-gamma h) v' + sqrt(Gamma h) R^n / m      (agitation, if any)
// One evaluation per step; end_forces() is F^{n+1} (made with the half-step velocities).
// Orders and caveats: README "Steppers".
#include "integrators/fixed_step.hpp"

namespace granudiff {

class VerletKick final : public FixedStepStepper {
public:
  explicit VerletKick(double dt) : FixedStepStepper(StepperKind::verlet, dt, Priming::evaluate) {}

private:
  void advance(State& state, Model& model) override;
};

} // namespace granudiff
