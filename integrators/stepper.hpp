#pragma once
// The stepper interface and the registry of steppers.
//
// A Stepper advances a State by one step of fixed size dt (given at construction, never set per
// step) through the Model's narrow interface (models/model.hpp): refresh_pairs, evaluate,
// commit_history, and the agitation parameters. It owns only its scratch space. After step()
// returns, positions, velocities, spins and histories all refer to time t + dt, so every
// observer works with every stepper. A stepper knows nothing of scenes, files or the CLI.
#include "integrators/stepper_traits.hpp"
#include "models/model.hpp"
#include "src/core/archive.hpp"
#include "src/core/contact_event.hpp"
#include "src/core/state.hpp"
#include "src/scene/stepper_params.hpp"

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace granudiff {

class Stepper {
public:
  virtual ~Stepper() = default;
  virtual void step(State& state, Model& model) = 0;
  virtual std::string name() const = 0;
  // Force evaluations done so far (for work-precision accounting).
  virtual long force_evaluations() const = 0;
  // Extra counters for the output file, named "group/name" (e.g. "integrator/rhs_evaluations");
  // each is written as attribute `name` of HDF5 group `/group`.
  virtual std::map<std::string, double> counters() const { return {}; }

  // Checkpoints. Contract: save/load between steps; load into a stepper built from the same
  // options with State and Model restored gives bitwise the uninterrupted run. save() writes what
  // the stepper carries from one step to the next (cached forces and the step they belong to,
  // evaluation counters, ARKODE's counters, time and step size, events not yet taken); after
  // load() into a freshly built stepper (make_stepper with the same options), with the State
  // copied back and Model::load done, every following step, force_evaluations(), counters() and
  // take_events() are bit for bit those of the uninterrupted run. The one documented exception
  // is deterministic adaptive ARKODE (integrators/arkode/arkode_erk.hpp). Names in the Archive
  // are prefixed by the stepper's name; loading another stepper's archive throws.
  // Tested for every registered stepper in tests/test_stepper_restart.cpp.
  virtual void save(Archive& out) const = 0;
  virtual void load(const Archive& in) = 0;

  // The contact forces of the step's last evaluation, at the positions the step returned (for
  // observers: virial, contact count). Each stepper's header says which velocities that
  // evaluation used (only the normal-damping part of the force and the virial depends on it);
  // a stepper with no such evaluation makes one (pure, not counted in force_evaluations()).
  // Calling it never changes the trajectory. The reference is valid until the next step.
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

// A stepper's registry row, declared at namespace scope in the stepper's own .cpp: its kind (a
// StepperKind value with its name, src/scene/stepper_params.hpp), its traits and its factory.
// Constructing it registers it (integrators/stepper_registry.cpp); a kind without a row, or
// with two, is a logic error (tests/test_stepper_selection.cpp makes every kind).
class StepperRow {
public:
  using Factory = std::unique_ptr<Stepper> (*)(const StepperOptions& options);
  StepperRow(StepperKind kind, StepperTraits traits, Factory make);
};

// A stepper from options (their names were checked by the reader: the kinds are enums).
std::unique_ptr<Stepper> make_stepper(const StepperOptions& options);
// What the stepper claims of itself (integrators/stepper_traits.hpp).
const StepperTraits& stepper_traits(StepperKind kind);

} // namespace granudiff
