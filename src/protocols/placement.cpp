#include "src/protocols/placement.hpp"

#include "src/core/errors.hpp"
#include "src/core/rng.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

namespace granudiff {

Eigen::Array2Xd place_randomly(const Eigen::ArrayXd& radius, const Box& box, std::uint64_t seed) {
  const int n = static_cast<int>(radius.size());
  const int max_attempts = 100000;
  const double rmax = radius.maxCoeff();
  // Grid of cells no smaller than the largest diameter: overlaps are found in the 3 x 3 block.
  int ncx = std::max(1, static_cast<int>(box.lx / (2 * rmax)));
  int ncy = std::max(1, static_cast<int>(box.ly / (2 * rmax)));
  // A sparse scene in a huge box: keep the grid O(N) (larger cells stay valid).
  while (static_cast<long>(ncx) * ncy > 4L * n + 16)
    ncx = std::max(1, ncx / 2), ncy = std::max(1, ncy / 2);
  std::vector<std::vector<int>> cells(static_cast<std::size_t>(ncx) * ncy);
  const CounterRng rng(seed, Stream::placement);
  Eigen::Array2Xd x(2, n);

  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return radius[a] > radius[b]; });

  for (int i : order) {
    bool placed = false;
    for (int k = 0; k < max_attempts && !placed; ++k) {
      const auto u = rng.uniform2(static_cast<std::uint64_t>(k), static_cast<std::uint32_t>(i));
      const double px = u[0] * box.lx, py = u[1] * box.ly;
      // Open boxes keep every disk inside; periodic ones may straddle the boundary.
      if (!box.periodic &&
          (px < radius[i] || px > box.lx - radius[i] || py < radius[i] || py > box.ly - radius[i]))
        continue;
      const int cx = std::min(ncx - 1, static_cast<int>(px / box.lx * ncx));
      const int cy = std::min(ncy - 1, static_cast<int>(py / box.ly * ncy));
      bool free = true;
      for (int a = -1; a <= 1 && free; ++a)
        for (int b = -1; b <= 1 && free; ++b) {
          int mx = cx + a, my = cy + b;
          if (box.periodic)
            mx = (mx + ncx) % ncx, my = (my + ncy) % ncy;
          else if (mx < 0 || my < 0 || mx >= ncx || my >= ncy)
            continue;
          for (int j : cells[mx + ncx * my]) {
            double dx = px - x(0, j), dy = py - x(1, j);
            if (box.periodic) minimum_image<true>(box, dx, dy);
            const double reach = radius[i] + radius[j];
            if (dx * dx + dy * dy < reach * reach) {
              free = false;
              break;
            }
          }
        }
      if (!free) continue;
      x(0, i) = px;
      x(1, i) = py;
      cells[cx + ncx * cy].push_back(i);
      placed = true;
    }
    if (!placed)
      throw InputError("initial.placement", "\"random\"",
                       "found no free spot for disk " + std::to_string(i) + " after " +
                           std::to_string(max_attempts) +
                           " tries; lower system.n or enlarge system.box");
  }
  return x;
}

} // namespace granudiff
