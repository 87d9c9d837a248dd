#include "integrators/fixed_step.hpp"

namespace granudiff {

void FixedStepStepper::step(State& state, Model& model) {
  if (primed_step_ != state.step || carried_.force.cols() != state.size()) {
    model.refresh_pairs(state);
    evaluate(model, state, 0.0, carried_);
    // The stored history, projected at the current geometry.
    if (priming_ == Priming::evaluate_and_commit) commit_history(state, carried_);
  }
  advance(state, model);
  primed_step_ = state.step;
}

// Everything a Forces holds except its history (committed into the State by then, so stale).
void FixedStepStepper::save(Archive& out) const {
  const std::string prefix = name() + ".";
  const Forces& f = carried_;
  out.put_array(prefix + "force", f.force);
  out.put_array(prefix + "torque", f.torque);
  out.put_reals(prefix + "slip_rate", f.slip_rate);
  out.put_real(prefix + "virial", f.virial);
  out.put_int(prefix + "contacts", f.contacts);
  out.put_real(prefix + "max_overlap", f.max_overlap);
  out.put_int(prefix + "primed_step", primed_step_);
  out.put_int(prefix + "evaluations", evaluations_);
}

// Another stepper's archive lacks these names: an error, not a silent mix-up.
void FixedStepStepper::load(const Archive& in) {
  const std::string prefix = name() + ".";
  Forces& f = carried_;
  in.get_array(prefix + "force", f.force, 2);
  in.get_array(prefix + "torque", f.torque);
  f.slip_rate = in.get_reals(prefix + "slip_rate");
  f.virial = in.get_real(prefix + "virial");
  f.contacts = static_cast<int>(in.get_int(prefix + "contacts"));
  f.max_overlap = in.get_real(prefix + "max_overlap");
  f.history.clear();
  primed_step_ = in.get_int(prefix + "primed_step");
  evaluations_ = static_cast<long>(in.get_int(prefix + "evaluations"));
}

// The carried history was committed into the State (a swap), so it is copied back from there.
const Forces& FixedStepStepper::end_forces(const State& state, const Model& model) {
  if (primed_step_ == state.step && carried_.force.cols() == state.size()) {
    carried_.history = state.history;
    return carried_;
  }
  model.evaluate(state, 0.0, fresh_);
  return fresh_;
}

} // namespace granudiff
