#pragma once
// The state plumbing of the fixed-step steppers (verlet, heun, euler, baoab, gjf): the one
// evaluation each carries from a step to the next (the next step starts from it), the step it
// belongs to, the evaluation count, their checkpoint, and end_forces() from that evaluation.
// The scheme is the subclass's advance(); this base imposes no stages on it.
#include "integrators/stepper.hpp"

#include <cstdint>

namespace granudiff {

class FixedStepStepper : public Stepper {
public:
  // Primes the carried evaluation if it does not belong to the State (first step, or a State
  // replaced from outside), then advance().
  void step(State& state, Model& model) final;
  std::string name() const final { return stepper_name(kind_); }
  long force_evaluations() const final { return evaluations_; }
  // The carried evaluation, its step and the count, under names prefixed "<name>.".
  void save(Archive& out) const final;
  void load(const Archive& in) final;
  // The carried evaluation when it belongs to the State (each scheme's header says at which
  // velocities it was made), else one pure evaluation at the State.
  const Forces& end_forces(const State& state, const Model& model) final;

protected:
  // How the carried evaluation is primed at a State: refresh the pairs and evaluate at h = 0;
  // `commit` also commits its history into the State (schemes whose carried evaluation is the
  // one at the end state, projecting the history there: heun, euler).
  enum class Priming { evaluate, evaluate_and_commit };
  FixedStepStepper(StepperKind kind, double dt, Priming priming)
      : kind_(kind), dt_(dt), priming_(priming) {}

  // One step of size dt() from the State, with carried() the evaluation at it. Advances time
  // and step, and leaves carried() as the evaluation the next step starts from.
  virtual void advance(State& state, Model& model) = 0;

  double dt() const { return dt_; }
  Forces& carried() { return carried_; }
  // model.evaluate(state, h, out), counted in force_evaluations().
  void evaluate(const Model& model, const State& state, double h, Forces& out) {
    model.evaluate(state, h, out);
    ++evaluations_;
  }

private:
  StepperKind kind_;
  double dt_;
  Priming priming_;
  Forces carried_;
  Forces fresh_;                  // end_forces() before the first step
  std::int64_t primed_step_ = -1; // the step whose State carried_ belongs to
  long evaluations_ = 0;
};

// The factory of a fixed-step stepper's registry row (StepperRow): the scheme at options.dt.
template <class FixedStep> std::unique_ptr<Stepper> make_fixed_step(const StepperOptions& o) {
  return std::make_unique<FixedStep>(o.dt);
}

} // namespace granudiff
