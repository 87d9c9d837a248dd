#pragma once
// Stratonovich stochastic Heun (stepper "heun"). y = (x, v, w, s), drift
// a(y) = (v, F/m - gamma v, tau/I, v_t), the step's velocity kick dW = sqrt(Gamma h) R^n / m:
//   predictor  y~      = y^n + h a(y^n) + dW
//   corrector  y^{n+1} = y^n + (h/2) (a(y^n) + a(y~)) + dW          (the same dW)
// a(y^n) is the carried evaluation. Each stage's evaluation (h = 0) forms its histories from the
// stored ones and the slip rates (Forces::history_step) and projects them on the cap. The pair list
// is fixed within the step and refreshed at its end, just before evaluate(y^{n+1}, 0), which is
// committed and carried as the next step's stage 1 and end_forces(). Two evaluations per step.
// Orders: README "Steppers".
#include "integrators/fixed_step.hpp"

namespace granudiff {

class StochasticHeun final : public FixedStepStepper {
public:
  explicit StochasticHeun(double dt)
      : FixedStepStepper(StepperKind::heun, dt, Priming::evaluate_and_commit) {
    predicted_.want_history = false;
  }

private:
  void advance(State& state, Model& model) override;
  Forces predicted_;               // stage 2: at y~ (rates only, no histories)
  State predictor_;                // y~: positions, velocities, spins (no pairs of its own)
  Eigen::Array2Xd kick_;           // dW of the step
  std::vector<double> start_rate_; // v_t(y^n) while the step's end evaluation writes start's
};

} // namespace granudiff
