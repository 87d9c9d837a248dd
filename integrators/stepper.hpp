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
};

// Names accepted by integrator.stepper.
const std::vector<std::string>& stepper_names();

// A stepper by name; throws InputError naming integrator.stepper for an unknown name.
std::unique_ptr<Stepper> make_stepper(const std::string& name, double dt);

} // namespace granudiff
