#pragma once
// The run file's own groups (README "Output"), written at the end of a run and read back:
// /summary, /run, /timing, the stepper's counters, /resumes, /calibration and /final. The
// observers write their groups through src/io/group.hpp, the preparation its /preparation
// through src/io/packing_file.hpp; everything else of a run file is written here, once.
#include "src/core/block_stats.hpp"
#include "src/core/state.hpp"
#include "src/io/output_file.hpp"
#include "src/io/packing_file.hpp"

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace granudiff {

// /calibration: the temperature calibration of Gamma (src/protocols/calibrate.hpp). The
// calibrated Gamma is /run Gamma (Gamma_source "calibrated"), the production T /summary's: each
// value is written once.
struct CalibrationRecord {
  double temperature_target = 0, Gamma_initial = 0;
  bool temperature_within_tolerance = true; // /summary temperature against the target
  MeanError equilibration_temperature;      // the calibration's last round, at the frozen Gamma
  std::int64_t equilibration_steps = 0, rounds = 0;
  double equilibration_time = 0;
};

// What a finished run records besides its observers' groups.
struct RunFileEnd {
  // /summary: production's second half (src/observables/thermo.hpp), and the run's counts:
  // force_evaluations is its one cost count (Stepper::force_evaluations, every evaluation).
  MeanError temperature, pressure;
  double pressure_contact = 0, pressure_over_kn = 0, contact_number = 0;
  std::int64_t neighbour_builds = 0, force_evaluations = 0;
  // /run: the kick strength and where it came from, production's first absolute step (the box,
  // the final time and step, production's last, are /final's).
  double Gamma = 0;
  std::string Gamma_source;
  std::int64_t first_step = 0;
  bool prepared_in_process = false;
  // /timing (wall clock, s), and the stepper's counters ("group/name" -> value).
  double prepare_seconds = 0, calibration_seconds = 0, equilibration_seconds = 0,
         production_seconds = 0, particle_steps_per_second = 0;
  std::map<std::string, double> counters;
  // /resumes: the resumes that changed integrator.dt (empty: none).
  std::vector<long long> dt_change_step;
  std::vector<double> dt_before, dt_after;
  std::optional<CalibrationRecord> calibration;
  // /final: its attributes n, box, phi, energy, seed, time, step (arrays from the state, radii
  // from the model; write_final_group).
  PackingRecord final_attributes;
};

// Writes the groups above into `out` (then OutputFile::finish() completes the file).
void write_run_end(OutputFile& out, const RunFileEnd& end, const State& state,
                   const Eigen::ArrayXd& radius);

// The calibrated, frozen Gamma of a run file: its /run Gamma when /run Gamma_source is
// "calibrated" or a path (a run that took its Gamma from another file, agitation.Gamma_from), so
// a chain of continuations leads back to the calibration. Files of schema_version 2 have it
// there too (and a copy in /calibration). InputError naming `key` for a file that is not a run
// file, or whose Gamma was the scene's.
double read_calibrated_Gamma(const std::string& path, const std::string& key);

} // namespace granudiff
