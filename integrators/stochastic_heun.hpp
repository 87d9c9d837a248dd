#pragma once
// Stratonovich stochastic Heun (stepper "heun"): predictor-corrector with one noise increment.
//
// State y = (x, v, w, s) (positions, velocities, spins, tangential histories), drift
// a(y) = (v, F/m - gamma v, tau/I, v_t), additive noise on v only: dW = sqrt(Gamma h) R / m
// (R: the step's unit kick, models/agitation.hpp). One step n -> n+1 of size h:
//   predictor  y~      = y^n + h a(y^n) + dW
//   corrector  y^{n+1} = y^n + (h/2) (a(y^n) + a(y~)) + dW          (the SAME dW)
// Written out: x~ = x + h v, v~ = v + h (F/m - gamma v) + dW, w~ = w + h tau/I, s~ = s + h v_t;
// x' = x + (h/2)(v + v~), v' = v + (h/2)(F/m - gamma v + F~/m - gamma v~) + dW,
// w' = w + (h/2)(tau + tau~)/I, s' = s + (h/2)(v_t + v_t~).
// Contact history: part of the state, so the predictor advances a copy (s~) and the corrector
// recomputes s' from the step's start. The Coulomb projection acts after each stage, inside
// evaluate(): the predictor state is evaluated with s~ stored and h = 0 (forces with Proj(s~) at
// the predicted geometry); at the end, evaluate(y^{n+1}, 0) projects s' (committed) and its
// forces are exactly stage 1 of the next step, so they are cached. The pair list stays fixed
// within the step: it is refreshed only at the step boundary, just before that evaluation.
// Without [agitation]: gamma = 0 and dW = 0, the explicit trapezoidal rule (RK2).
//
// Orders for this SDE (additive noise, Gaussian kicks): strong order 1, weak order 2 (e.g.
// stationary variances of an Ornstein-Uhlenbeck disk or a harmonic trap, error O(h^2)). With
// uniform kicks (fourth moment 1.8 instead of 3) weak order 2 survives only for observables
// that see no more than the variance of the kicks (second moments of linear problems); generic
// observables fall to weak order 1. A free disk's diffusion coefficient is exact at every h (its
// stationary <v^2> is low by (gamma h)^2 / 4). Deterministic order 2 for smooth forces.
// Velocity-dependent forces (normal damping, slip rate v_t): evaluated at each stage's own
// velocities, i.e. treated exactly like the rest of the drift, so they keep order 2. Measured
// on oblique two-disk impacts without normal damping (tests/test_stepper_deterministic.cpp):
// order 1.9 (sticking) and 2.8 (gross sliding on the Coulomb cap). With normal damping the
// force jumps from 0 to gamma_n |v_n| at contact onset: every fixed-step scheme, this one
// included, is then first order per collision (error ~ gamma_n |v_n| h / m_eff, depending on
// where in the step the contact begins).
// Cost: two force evaluations per step (stage 1 reused from the end of the previous step).
// end_forces(): the end-of-step evaluation at y^{n+1} itself (the returned positions, velocities,
// spins and projected histories), which is also the next step's stage 1. save(): that
// evaluation, its step, the count.
#include "integrators/stepper.hpp"

#include <cstdint>

namespace granudiff {

class StochasticHeun final : public Stepper {
public:
  explicit StochasticHeun(double dt) : dt_(dt) {}
  void step(State& state, Model& model) override;
  std::string name() const override { return "heun"; }
  long force_evaluations() const override { return evaluations_; }
  void save(Archive& out) const override;
  void load(const Archive& in) override;
  const Forces& end_forces(const State& state, const Model& model) override;

private:
  double dt_;
  Forces start_;                  // stage 1: forces, torques, slip rates at y^n
  Forces predicted_;              // stage 2: at y~
  State predictor_;               // y~ (same pair list as the state)
  Eigen::Array2Xd kick_;          // dW of the step
  Eigen::Array2Xd drift_;         // F/m - gamma v at y^n
  std::int64_t primed_step_ = -1; // step at which start_ holds stage 1
  long evaluations_ = 0;
  Forces fresh_; // end_forces() before the first step
};

} // namespace granudiff
