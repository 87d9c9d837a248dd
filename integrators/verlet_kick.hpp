#pragma once
// Velocity Verlet with kicks (stepper "verlet", the default).
//
// Scheme, one step n -> n+1 of size h (F^n: forces from the end of the previous step):
//   v^{n+1/2} = v^n + (h/2) F^n / m,          w^{n+1/2} = w^n + (h/2) tau^n / I
//   x^{n+1}   = x^n + h v^{n+1/2}
//   s^{n+1}   = Proj_cap[ s^n + h v_t(x^{n+1}, v^{n+1/2}, w^{n+1/2}) ]   (tangential history)
//   F^{n+1}, tau^{n+1} = forces at (x^{n+1}, v^{n+1/2}, w^{n+1/2}, s^{n+1})
//   v' = v^{n+1/2} + (h/2) F^{n+1} / m,      w^{n+1} = w^{n+1/2} + (h/2) tau^{n+1} / I
//   v^{n+1} = exp(-gamma h) v' + sqrt(Gamma h) R^n / m      (agitation, if any)
// Orders: second order (deterministic, conservative forces); the velocity-dependent forces
// (normal damping, the history rate v_t) use the half-step velocities, which is first order in
// general; with additive noise the scheme is weak order 1 (strong order 1 for additive noise).
// Cost: one force evaluation per step.
// end_forces(): the step's own evaluation F^{n+1}, tau^{n+1} at x^{n+1} and s^{n+1}, made with the
// half-step velocities v^{n+1/2}, w^{n+1/2} (so its normal damping, and hence its virial, is that
// of v^{n+1/2}, not of the returned v^{n+1}). save(): that evaluation (the next step's first half
// kick reads it), the step it belongs to and the evaluation count.
#include "integrators/stepper.hpp"

namespace granudiff {

class VerletKick final : public Stepper {
public:
  explicit VerletKick(double dt) : dt_(dt) {}
  void step(State& state, Model& model) override;
  std::string name() const override { return "verlet"; }
  long force_evaluations() const override { return evaluations_; }
  void save(Archive& out) const override;
  void load(const Archive& in) override;
  const Forces& end_forces(const State& state, const Model& model) override;

private:
  double dt_;
  Forces forces_;
  Forces fresh_;                  // end_forces() before the first step
  std::int64_t primed_step_ = -1; // step at which forces_ holds F^n
  long evaluations_ = 0;
};

} // namespace granudiff
