#pragma once
// The scene's choice of observers, run.observers, and the sections of the observers: [displacement]
// (src/observables/displacement.hpp and its D fit, diffusion_fit.hpp), [pdf] (pdf.hpp), [traces]
// (traces.hpp) and [fields] (fields.hpp): their parameters and readers. The keys are declared in
// observer_params.cpp.
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace granudiff {

class Reader;

// The fit keys of [displacement]: the window of the D line and the diffusive tolerance.
struct DiffusionFitParams {
  double window_t0 = NAN, window_t1 = NAN; // the D window; NaN: the default decade
  double tolerance = 0.05;                 // on |slope - 1| for not_diffusive
};

// [displacement]: how often positions are sampled, how dense the lag grid is, and the D fit.
struct DisplacementParams {
  std::int64_t every = 100;  // displacement.every: sampling interval in steps (0: no observer)
  int points_per_decade = 8; // displacement.points_per_decade: lags per decade, 1 to 20
  // displacement.fit_window = [t0, t1] (0 < t0 < t1, time units; [] or absent: the decade
  // ending at the longest lag <= run / 16) and displacement.diffusive_tolerance (0 to 1).
  DiffusionFitParams fit;
};

// Reads [displacement]; displacement.every defaults to run.check_every.
DisplacementParams read_displacement(Reader& in, std::int64_t check_every);

// [pdf]: P(d_x, t), P(d_y, t) of single-disk displacements relative to the centre of mass.
struct PdfParams {
  std::int64_t every = 0;         // sampling interval in steps (0: no /pdf)
  std::vector<std::int64_t> lags; // lag steps, increasing positive multiples of every
};

// [traces]: squared displacements of 50 disks (fewer if N < 50) chosen by run.seed.
struct TracesParams {
  std::int64_t every = 0; // sampling interval in steps (0: no /traces)
};

// [fields]: the displacement field of every disk over intervals from production start.
struct FieldsParams {
  std::vector<std::int64_t> intervals; // steps, each capped at run.steps (empty: no /fields)
};

// The observers run.observers may list, in the order of the registry: thermo, pdf, traces,
// fields, displacement (README "Observers"). The trajectory (run.trajectory_every) and the
// two-disk contact record (/collision) are not chosen there.
const std::vector<std::string>& observer_names();

// run.observers: the observers of production, each name at most once ([] none; absent:
// ["thermo"]). InputError naming the key, the value and the allowed names otherwise.
std::vector<std::string> read_observers(Reader& in);

// Which observers a run's production stage has, and their parameters (the registry's input,
// src/observables/registry.hpp). A listed observer whose own interval key is 0 (pdf.every = 0,
// ...) is still off, as before run.observers existed.
struct ObserverParams {
  std::vector<std::string> observers; // run.observers
  bool listed(const std::string& name) const {
    for (const std::string& o : observers)
      if (o == name) return true;
    return false;
  }
  std::int64_t check_every = 100;    // /thermo: every run.check_every steps
  std::int64_t trajectory_every = 0; // /trajectory: every run.trajectory_every steps (0: none)
  bool collisions = false;           // /collisions: the two-disk scenes' contact events
  DisplacementParams displacement;
  PdfParams pdf;
  TracesParams traces;
  FieldsParams fields;
};

// Read and validate with the run's length and check interval (the defaults depend on them);
// defaults are recorded. InputError naming the key otherwise.
PdfParams read_pdf(Reader& in, const DisplacementParams& displacement, std::int64_t check_every);
TracesParams read_traces(Reader& in, std::int64_t check_every);
FieldsParams read_fields(Reader& in);

} // namespace granudiff
