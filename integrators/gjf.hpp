#pragma once
// Gronbech-Jensen-Farago Langevin integrator (stepper "gjf"). One step of size h, F^n the
// carried evaluation, a = (1 - gamma h/2) / (1 + gamma h/2), b = 1 / (1 + gamma h/2):
//   x^{n+1} = x^n + b h v^n + (b h^2 / (2m)) F^n + (b h / (2m)) beta^n
//   v^{n+1} = a v^n + (h / (2m)) (a F^n + F^{n+1}) + (b / m) beta^n
//   beta^n  = sqrt(Gamma h) R^n, the same in both lines; spins by Verlet half kicks
//   F^{n+1}, tau^{n+1}, s^{n+1} at (x^{n+1}, vbar = (x^{n+1} - x^n) / h, w^{n+1/2})
// Without [agitation] a = b = 1 and the step is "verlet" bit for bit. One evaluation per step;
// end_forces() is F^{n+1} (made with vbar). Noise convention, exact properties, orders:
// README "Steppers".
#include "integrators/fixed_step.hpp"

namespace granudiff {

class GronbechJensenFarago final : public FixedStepStepper {
public:
  explicit GronbechJensenFarago(double dt)
      : FixedStepStepper(StepperKind::gjf, dt, Priming::evaluate) {}

private:
  void advance(State& state, Model& model) override;
  Eigen::Array2Xd half_;    // v^n + (h/(2m)) F^n
  Eigen::Array2Xd impulse_; // beta^n
};

} // namespace granudiff
