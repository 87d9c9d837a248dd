#pragma once
// The library entry of a run: run_scene(scene, options) -> result. The CLI, the tests and the
// sweep call it. A run is a sequence of stages on one absolute step clock (State::step):
//   prepare      when the scene gives system.phi and no initial.from: the packing is prepared
//                in-process by the protocol of `granudiff prepare` (same bits), recorded in
//                /preparation; not checkpointed (it is deterministic: a resume redoes nothing
//                of it, the checkpoint holds the state it led to);
//   calibrate    with agitation.temperature: Gamma is calibrated (src/protocols/calibrate.hpp);
//   equilibrate  run.equilibrate steps at the production Gamma, unmeasured;
//   production   run.steps steps, seen by the observers (src/observables/registry.cpp).
// Every run.check_every absolute steps, and at the end of each stage, the state is checked for
// stability (UnstableRun). With an output file and run.checkpoint_every = k, a checkpoint
// (src/io/checkpoint_file.hpp) is written after every absolute step that is a multiple of k;
// SIGINT and SIGTERM write one and stop (Interrupted). options.resume continues from the
// checkpoint beside the output file: the output then equals, dataset for dataset, that of the
// uninterrupted run (the group /timing, wall-clock figures, aside).
// Output is never silently replaced: an existing output file (or an interrupted run's
// checkpoint) without options.resume is refused unless options.force, and a forced run replaces
// the old file only by the final rename. A finished run keeps its last checkpoint beside it
// (whatever run.checkpoint_every); options.resume then does nothing when run.steps is the
// finished run's (result.already_finished) and, with a larger run.steps, continues production
// to the new length: the output equals that of the run asked for at the longer length at once
// (README "Extending a run").
// The Scene ends here (and in the command line): the simulation, the compression, the model
// and the observers get the parameters built from it below and in Scene::model_params() and
// Scene::observer_params(), never the Scene.
#include "src/observables/diffusion_fit.hpp"
#include "src/observables/observer.hpp"
#include "src/observables/thermo.hpp"
#include "src/protocols/calibrate.hpp"
#include "src/run/simulation.hpp"
#include "src/scene/packing_params.hpp"
#include "src/scene/scene.hpp"
#include "src/scene/simulation_params.hpp"

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace granudiff {

struct RunOptions {
  std::string out;                             // output file ("" for none: no checkpoints either)
  bool resume = false;                         // continue from checkpoint_path(out) when it exists
  bool force = false;                          // replace an existing output (at the final rename)
  bool progress = false;                       // progress lines on stderr (src/run/progress.hpp)
  std::function<void(const std::string&)> log; // stage messages (the CLI prints them)
  // For tests: behave as if SIGTERM had arrived during this absolute step (-1: never).
  std::int64_t interrupt_at = -1;
  // Observers added after the scene's own (tests); they see production like the others.
  std::vector<std::unique_ptr<Observer>> extra_observers;
};

struct StageSeconds {
  double prepare = 0, calibration = 0, equilibration = 0, production = 0;
  double total() const { return prepare + calibration + equilibration + production; }
};

struct RunResult {
  ThermoSummary thermo;                  // production, second half
  std::optional<DiffusionFit> diffusion; // from /displacement (absent with displacement.every = 0)
  std::optional<CalibrationResult> calibration;
  bool temperature_outside_tolerance = false; // calibrated, and production T misses the target
  double Gamma = 0;                           // the kick strength of production (0: none)
  std::string Gamma_source;                   // "scene", "calibrated", or the Gamma_from file
  StageSeconds seconds;
  double particle_steps_per_second = 0; // production
  long neighbour_builds = 0, force_evaluations = 0;
  std::int64_t first_step = 0, last_step = 0; // production on the absolute step clock
  std::int64_t resumed_at = -1;               // step of the checkpoint resumed from; -1: none
  bool prepared = false;                      // the packing was prepared in-process
  bool already_finished = false; // resume of a finished run at its own length: nothing done
  Simulation sim;                // as the run left it
};

RunResult run_scene(const Scene& scene, RunOptions& options);

// What a simulation is built from: the scene's model, stepper and start.
SimulationParams simulation_params(const Scene& scene);
// build_simulation(simulation_params(scene), start) (src/run/simulation.hpp).
Simulation build_simulation(const Scene& scene, const PackingRecord* start = nullptr);
// What the compression starts from (prepare, jam, and a run at system.phi): the scene's model,
// initial box, start positions, run.seed, [prepare] and its preparation key.
PackingParams packing_params(const Scene& scene);

// The calibration stage alone on a simulation built from `scene` (no file, no checkpoints):
// leaves the model at the calibrated Gamma and the state where the calibration ended.
CalibrationResult calibrate_temperature(const Scene& scene, Simulation& sim,
                                        const std::function<void(const std::string&)>& log);

} // namespace granudiff
