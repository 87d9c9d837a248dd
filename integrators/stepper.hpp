#pragma once
// The stepper interface and the registry of steppers.
//
// A Stepper advances a State by one step of fixed size dt (given at construction, never set per
// step) through the Model's narrow interface (models/model.hpp): refresh_pairs, evaluate,
// commit_history, and the agitation parameters. It owns only its scratch space. After step()
// returns, positions, velocities, spins and histories all refer to time t + dt, so every
// observer works with every stepper. A stepper knows nothing of scenes, files or the CLI.
#include "models/model.hpp"
#include "src/state.hpp"

#include "src/scene.hpp"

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
  // Extra counters for the output file, named "group/name" (e.g. "integrator/rhs_evaluations",
  // "collision/t_start"); each is written as attribute `name` of HDF5 group `/group`.
  virtual std::map<std::string, double> counters() const { return {}; }
};

// Names accepted by integrator.stepper.
const std::vector<std::string>& stepper_names();

// Throws InputError for an unknown stepper name, or an option value the stepper rejects
// (e.g. an unknown ARKODE table), listing the valid ones.
void validate_stepper_options(const StepperOptions& options);

// A stepper from validated options.
std::unique_ptr<Stepper> make_stepper(const StepperOptions& options);

} // namespace granudiff
