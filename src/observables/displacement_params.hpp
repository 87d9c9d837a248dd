#pragma once
// The keys of the displacement observer ([displacement], declared in
// src/observables/displacement.cpp): how often positions are sampled and how dense the lag grid
// is.
#include <cstdint>

namespace granudiff {

class Reader;

struct DisplacementParams {
  std::int64_t every = 100;  // displacement.every: sampling interval in steps (0: no observer)
  int points_per_decade = 8; // displacement.points_per_decade: lags per decade, 1 to 20
};

// Reads [displacement]; displacement.every defaults to run.check_every.
DisplacementParams read_displacement(Reader& in, std::int64_t check_every);

} // namespace granudiff
