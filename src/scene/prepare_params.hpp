#pragma once
// The [prepare] and [jam] sections of a scene: parameters of the quasistatic compression
// (src/protocols/compress.hpp, fire.hpp) and of the jamming-point measurement
// (src/protocols/jam.hpp), with their readers. The keys are declared in prepare_params.cpp.
#include <cstdint>

namespace granudiff {

class Reader;

// Quasistatic compression ([prepare]).
struct PrepareParams {
  double phi_initial = 0.4;  // area fraction of the default placement box
  double dphi = 1e-3;        // area-fraction increment of one affine step above phi_fine
  double dphi_coarse = 0.01; // ... and below phi_fine, far from jamming
  double phi_fine = 0.7;
  double force_tolerance = 1e-4;          // relaxed when max |F_i| and max |tau_i| / R_i are below
  double fire_dt = 3e-4;                  // FIRE's initial step (its largest is 10 times this)
  std::int64_t max_relax_steps = 200'000; // per relaxation; more is a compression that failed
};

// Jamming-point measurement ([jam]).
struct JamParams {
  std::int64_t seeds = 5;           // packings, seeds run.seed, run.seed + 1, ...
  double pressure_threshold = 1e-6; // phi_J: first phi with P / Kn above this
  double pressure_stop = 1e-4;      // compression stops once P / Kn exceeds this
  double phi_max = 0.9;             // ... or phi reaches this
};

// Read and validate the sections (defaults recorded); InputError naming the key otherwise.
PrepareParams read_prepare(Reader& in);
JamParams read_jam(Reader& in);

} // namespace granudiff
