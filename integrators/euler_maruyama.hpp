#pragma once
// Euler-Maruyama (stepper "euler"), the low-order reference. One step of size h, with F^n,
// tau^n, v_t^n the carried evaluation at y^n:
//   x^{n+1} = x^n + h v^n,   v^{n+1} = v^n + h (F^n / m - gamma v^n) + sqrt(Gamma h) R^n / m
//   w^{n+1} = w^n + h tau^n / I,   s^{n+1} = Proj_cap[ s^n + h v_t^n ]
// The projection acts at the end state: evaluate(y^{n+1}, 0) projects s^{n+1} with the cap of
// the new geometry, is committed, and is carried as the next step's drift and end_forces().
// One evaluation per step. Orders and its energy gain in contacts: README "Steppers".
#include "integrators/fixed_step.hpp"

namespace granudiff {

class EulerMaruyama final : public FixedStepStepper {
public:
  explicit EulerMaruyama(double dt)
      : FixedStepStepper(StepperKind::euler, dt, Priming::evaluate_and_commit) {}

private:
  void advance(State& state, Model& model) override;
};

} // namespace granudiff
