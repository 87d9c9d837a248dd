#pragma once
// The logarithmic lag grid of the displacement moments (README "Displacement moments"): lags in
// samples, ~points_per_decade per decade, each rounded to the stride 10^k of its level k (0
// below 100 samples, k for [10^(k+1), 10^(k+2))), so that the multi-level correlator
// (src/observables/displacement.hpp) holds every lag exactly; the default PDF lags sit on it.
#include <cstdint>

namespace granudiff {

// 10^k for k >= 0.
std::int64_t power10(int k);
// The level of a lag: 0 below 100 samples, k for [10^(k+1), 10^(k+2)).
int lag_level(std::int64_t lag);
// The i-th grid point, round(10^(i / points_per_decade)) rounded to its level's stride, >= 1
// (before duplicates are dropped).
std::int64_t lag_grid_point(int i, int points_per_decade);

} // namespace granudiff
