#pragma once
// The stepper interface and the registry of steppers.
//
// A Stepper advances a State by one step of fixed size dt (given at construction, never set per
// step) through the Model's narrow interface (models/model.hpp): refresh_pairs, evaluate,
// commit_history, and the agitation parameters. It owns only its scratch space. After step()
// returns, positions, velocities, spins and histories all refer to time t + dt, so every
// observer works with every stepper. A stepper knows nothing of scenes, files or the CLI.
#include "integrators/stepper_options.hpp"
#include "models/model.hpp"
#include "src/core/archive.hpp"
#include "src/core/state.hpp"

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace granudiff {

// A non-smooth point of the contact law that a stepper located in time.
struct ContactEvent {
  enum Kind { onset, release } kind;
  double time;
  int i, j; // the pair
};

class Stepper {
public:
  virtual ~Stepper() = default;
  virtual void step(State& state, Model& model) = 0;
  virtual std::string name() const = 0;
  // Force evaluations done so far (for work-precision accounting).
  virtual long force_evaluations() const = 0;
  // Extra counters for the output file, named "group/name" (e.g. "integrator/rhs_evaluations",
  // "collision/t_start"); each is written as attribute `name` of HDF5 group `/group`.
  virtual std::map<std::string, double> counters() const { return {}; }

  // What the stepper carries from one step to the next (cached forces, counters, an adaptive
  // step size): save() writes it between two steps; load() into a stepper freshly built from
  // the same options, with the State and the Model restored, makes every following step bit for
  // bit that of the uninterrupted run.
  virtual void save(Archive& out) const { (void)out; }
  virtual void load(const Archive& in) { (void)in; }

  // The contact forces of the step's last evaluation, at the positions the step returned (for
  // observers: virial, contact count). A stepper that keeps no such evaluation makes one (pure).
  virtual const Forces& end_forces(const State& state, const Model& model) {
    model.evaluate(state, 0.0, end_forces_);
    return end_forces_;
  }

  // Events the stepper located during the steps since the last call (contact onset and release,
  // ARKODE in two-disk scenes); observers record them.
  virtual std::vector<ContactEvent> take_events() { return {}; }

private:
  Forces end_forces_;
};

// Names accepted by integrator.stepper.
const std::vector<std::string>& stepper_names();

// Throws InputError for an unknown stepper name, or an option value the stepper rejects
// (e.g. an unknown ARKODE table), listing the valid ones.
void validate_stepper_options(const StepperOptions& options);

// A stepper from validated options.
std::unique_ptr<Stepper> make_stepper(const StepperOptions& options);

} // namespace granudiff
