#pragma once
// ARKODE ERKStep (SUNDIALS 6.x) with operator-split kicks (stepper "arkode"): the
// high-accuracy deterministic reference. Per macro step of dt: the ERK flow Phi_dt of
//   x' = v,  v' = F / m - gamma v,  w' = tau / I,  s' = v_t
// (one step of integrator.table, or error-controlled steps <= dt with integrator.adaptive),
// the histories projected on the Coulomb cap after every accepted step, and the kicks split
// off: lie y <- K(1) Phi_dt y, strang y <- K(1/2) Phi_dt K(1/2) y (the same R^n both sides).
// Contract: after step() the State is at t + dt like every stepper; in two-disk scenes root
// finding restarts at contact onset, release and the normal-force clamp, and take_events()
// returns them; force_evaluations() counts right-hand sides plus cap projections; end_forces()
// is an evaluation at the returned state (velocities after the kick). save/load resume bit for
// bit except deterministic adaptive runs (README "Steppers", "Restarts"). Orders, cost per step,
// the state vector and the files of this folder: README "Steppers", "ARKODE in detail".
#include "integrators/arkode_stepper.hpp"

#include <memory>
#include <string>
#include <vector>

namespace granudiff {

class ArkodeErk final : public Stepper {
public:
  explicit ArkodeErk(const StepperOptions& options);
  ~ArkodeErk() override;
  ArkodeErk(const ArkodeErk&) = delete;
  ArkodeErk& operator=(const ArkodeErk&) = delete;

  void step(State& state, Model& model) override;
  std::string name() const override { return stepper_name(StepperKind::arkode); }
  // Right-hand-side evaluations plus cap projections.
  long force_evaluations() const override;
  // integrator/{steps, step_attempts, rhs_evaluations, error_test_failures, projections,
  // resets, root_returns}.
  std::map<std::string, double> counters() const override;
  void save(Archive& out) const override;
  void load(const Archive& in) override;
  const Forces& end_forces(const State& state, const Model& model) override;
  // Contact onset and release of the two-disk pair, located by root finding.
  std::vector<ContactEvent> take_events() override;

private:
  struct Impl; // everything that touches SUNDIALS
  std::unique_ptr<Impl> impl_;
};

} // namespace granudiff
