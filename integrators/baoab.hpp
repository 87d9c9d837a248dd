#pragma once
// BAOAB (Leimkuhler-Matthews) for agitated frictional disks (stepper "baoab"). One step of
// size h, F^n the carried evaluation (the previous step's last B):
//   B  v_B = v^n + (h/2) F^n / m,          w^{n+1/2} = w^n + (h/2) tau^n / I
//   A  x  += (h/2) v_B
//   O  v_O = exp(-gamma h) v_B + c sqrt(Gamma h) R^n / m,  c^2 = (1 - exp(-2 gamma h)) / (2 gamma
//   h) A  x  += (h/2) v_O;  F^{n+1}, tau^{n+1}, s^{n+1} at (x^{n+1}, vbar = (v_B + v_O)/2,
//   w^{n+1/2}) B  v^{n+1} = v_O + (h/2) F^{n+1} / m,  w^{n+1} = w^{n+1/2} + (h/2) tau^{n+1} / I
// Without [agitation] O is the identity and the step is "verlet" bit for bit. One evaluation
// per step; end_forces() is F^{n+1} (made with vbar). The exact O step, the history at the
// drift velocity, orders: README "Steppers".
#include "integrators/fixed_step.hpp"

namespace granudiff {

class Baoab final : public FixedStepStepper {
public:
  explicit Baoab(double dt) : FixedStepStepper(StepperKind::baoab, dt, Priming::evaluate) {}

private:
  void advance(State& state, Model& model) override;
  Eigen::Array2Xd drift_velocity_; // vbar, swapped into the state for the evaluation
};

} // namespace granudiff
