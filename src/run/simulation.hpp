#pragma once
// A run assembled from a scene: state, model and stepper, plus the run loop with its
// stability checks, thermo sampling and output.
#include "integrators/stepper.hpp"
#include "models/model.hpp"
#include "src/scene/scene.hpp"
#include "src/core/state.hpp"

#include <functional>
#include <memory>

namespace granudiff {

class RunWriter;

struct Simulation {
  Scene scene;
  State state;
  std::unique_ptr<Model> model;
  std::unique_ptr<Stepper> stepper;
};

// Builds the state (explicit or random placement, or a packing file with initial.from: its box,
// positions and contact histories), the model and the stepper; rejects overlapping initial
// disks (except in a packing) and a packing whose N, radii or phi differ from the scene's with
// InputError.
Simulation build_simulation(const Scene& scene);

// Throws UnstableRun (naming `step`) for non-finite positions, velocities or spins, or an overlap
// above 20% of R_i + R_j met by any force evaluation since the last check.
void check_stable(const Simulation& sim, std::int64_t step);

struct RunSummary {
  double temperature = 0, temperature_error = 0; // mean over the second half, block error
  double pressure = 0, pressure_contact = 0;
  double contact_number = 0;
  double wall_seconds = 0;
  double particle_steps_per_second = 0;
  long neighbour_builds = 0;
  long force_evaluations = 0;
};

// Advances scene.steps steps. Every run.check_every steps it checks for non-finite values and
// for overlaps above 20% of R_i + R_j met by any force evaluation since the last check, throwing
// UnstableRun with the step and the cause.
// Thermo is sampled at those checks over the second half of the run. `writer` may be null.
RunSummary run_simulation(Simulation& sim, RunWriter* writer);

} // namespace granudiff
