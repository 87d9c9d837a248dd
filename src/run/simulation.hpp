#pragma once
// A run assembled from its parameters (src/scene/simulation_params.hpp, built from a scene by
// src/run/run_scene.hpp): state, model and stepper. The parameters are read, never changed: what
// the start brings (a packing's box) lives in the model and the state.
#include "integrators/stepper.hpp"
#include "models/model.hpp"
#include "src/core/state.hpp"
#include "src/io/packing_file.hpp"
#include "src/scene/model_params.hpp"
#include "src/scene/simulation_params.hpp"
#include "src/scene/stepper_params.hpp"

#include <memory>

namespace granudiff {

struct Simulation {
  State state;
  std::unique_ptr<Model> model;
  std::unique_ptr<Stepper> stepper;
  StepperOptions integrator; // what the stepper was built from (its dt and kind, for the
                             // stability check)
};

// Builds the state from explicit or random placement, or from `start` (a packing, a run's final
// state or a checkpoint's state: box, positions, velocities, spins, contact histories, time and
// step), then the model and the stepper. Rejects overlapping initial disks (except when starting
// from a file) and a start whose N, radii or phi differ from the parameters', with InputError.
// With start == nullptr and params.from set, the file is read here.
Simulation build_simulation(const SimulationParams& params, const PackingRecord* start = nullptr);

// The same from a state saved in a checkpoint, exactly: no list refresh, no checks.
Simulation restore_simulation(const ModelParams& model, const StepperOptions& integrator,
                              const Box& box, State state);

// Throws UnstableRun (naming `step`) for non-finite positions, velocities or spins, or an overlap
// above 20% of R_i + R_j met by any force evaluation since the last check: the stateless part of
// a run's check (src/run/stability.hpp, which also watches the energy; defined there).
void check_stable(const Simulation& sim, std::int64_t step);

} // namespace granudiff
