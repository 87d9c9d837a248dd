#pragma once
// Euler-Maruyama (stepper "euler"): the low-order reference.
//
// State y = (x, v, w, s) (positions, velocities, spins, tangential histories), drift
// a(y) = (v, F/m - gamma v, tau/I, v_t), additive noise on v only. One step n -> n+1 of size h:
//   x^{n+1} = x^n + h v^n
//   v^{n+1} = v^n + h (F^n / m - gamma v^n) + dW^n,     dW^n = sqrt(Gamma h) R^n / m
//   w^{n+1} = w^n + h tau^n / I
//   s^{n+1} = Proj_cap[ s^n + h v_t^n ]
// with F^n, tau^n, v_t^n evaluated at y^n (F, tau with the stored history s^n). The projection
// on the Coulomb cap acts at the END state: s^n + h v_t^n is stored, evaluate(y^{n+1}, 0)
// projects it with the cap of the new geometry, and that evaluation is committed and cached as
// the drift of the next step. Without [agitation]: gamma = 0 and dW = 0 (explicit Euler).
//
// Orders for this SDE (additive noise): strong order 1, weak order 1. Deterministic order 1.
// Velocity-dependent forces (normal damping, the slip rate v_t) are explicit at y^n, consistent
// with the rest of the drift: nothing lowers the order further (measured 1.02 on oblique
// impacts, tests/test_stepper_deterministic.cpp). Free-disk diffusion coefficient: exact.
// Stability: explicit Euler amplifies an undamped oscillation by (1 + (omega h)^2)^{1/2} per step,
// so a contact gains energy; use it as a reference for order studies, not for production.
// Cost: one force evaluation per step (plus one on the first step).
// end_forces(): the end-of-step evaluation at y^{n+1} itself (the returned positions, velocities,
// spins and projected histories), which is also the next step's drift. save(): that evaluation,
// its step, the count.
#include "integrators/stepper.hpp"

#include <cstdint>

namespace granudiff {

class EulerMaruyama final : public Stepper {
public:
  explicit EulerMaruyama(double dt) : dt_(dt) {}
  void step(State& state, Model& model) override;
  std::string name() const override { return "euler"; }
  long force_evaluations() const override { return evaluations_; }
  void save(Archive& out) const override;
  void load(const Archive& in) override;
  const Forces& end_forces(const State& state, const Model& model) override;

private:
  double dt_;
  Forces forces_;                 // F, tau, v_t at the start of the step
  std::int64_t primed_step_ = -1; // step at which forces_ holds them
  long evaluations_ = 0;
  Forces fresh_; // end_forces() before the first step
};

} // namespace granudiff
