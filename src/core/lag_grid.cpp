#include "src/core/lag_grid.hpp"

#include <algorithm>
#include <cmath>

namespace granudiff {

std::int64_t power10(int k) {
  std::int64_t p = 1;
  while (k-- > 0)
    p *= 10;
  return p;
}

int lag_level(std::int64_t lag) {
  int k = 0;
  while (lag >= power10(k + 2))
    ++k;
  return k;
}

std::int64_t lag_grid_point(int i, int points_per_decade) {
  const double g = std::round(std::pow(10.0, double(i) / points_per_decade));
  const std::int64_t stride = power10(lag_level(std::int64_t(g)));
  return std::max<std::int64_t>(1, std::llround(g / double(stride)) * stride);
}

} // namespace granudiff
