#pragma once
// The keys of the displacement observer ([displacement], declared in
// src/observables/displacement.cpp): how often positions are sampled, how dense the lag grid
// is, and the D fit's window and diffusive tolerance (src/observables/diffusion_fit.hpp).
#include "src/observables/diffusion_fit.hpp"

#include <cstdint>

namespace granudiff {

class Reader;

struct DisplacementParams {
  std::int64_t every = 100;  // displacement.every: sampling interval in steps (0: no observer)
  int points_per_decade = 8; // displacement.points_per_decade: lags per decade, 1 to 20
  // displacement.fit_window = [t0, t1] (0 < t0 < t1, time units; [] or absent: the decade
  // ending at the longest lag <= run / 16) and displacement.diffusive_tolerance (0 to 1).
  DiffusionFitParams fit;
};

// Reads [displacement]; displacement.every defaults to run.check_every.
DisplacementParams read_displacement(Reader& in, std::int64_t check_every);

} // namespace granudiff
