#pragma once
// What a simulation is built from (src/run/simulation.hpp: build_simulation): the model's and
// the stepper's parameters and the start of [system] and [initial]. The run layer builds it from
// a scene (src/run/run_scene.hpp: simulation_params).
#include "src/scene/model_params.hpp"
#include "src/scene/stepper_params.hpp"

#include <Eigen/Core>
#include <optional>
#include <string>

namespace granudiff {

struct SimulationParams {
  ModelParams model;
  StepperOptions integrator;
  double lx = 0, ly = 0;     // the box (0 with `from` until the file is read)
  bool periodic = true;      // system.periodic
  std::optional<double> phi; // system.phi: a start file's phi must equal it
  std::string from;          // initial.from: a packing, run or checkpoint file; "" if none
  std::string placement;     // "random": random sequential placement; "": `position`
  Eigen::Array2Xd position;  // explicit start positions (empty with placement "random")
  Eigen::Array2Xd velocity;  // empty: all zero
  Eigen::ArrayXd omega;      // empty: all zero
};

} // namespace granudiff
