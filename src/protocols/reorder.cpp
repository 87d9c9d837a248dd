#include "src/protocols/reorder.hpp"

#include "src/core/box.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <stdexcept>

namespace granudiff {

namespace {
// Index along the Hilbert curve of cell (x, y) in a 2^order x 2^order grid (the classic
// rotate-and-reflect walk from the most significant bit down).
std::uint64_t hilbert_index(std::uint32_t x, std::uint32_t y, int order) {
  std::uint64_t d = 0;
  for (std::uint32_t s = std::uint32_t(1) << (order - 1); s > 0; s >>= 1) {
    const std::uint32_t rx = (x & s) ? 1 : 0, ry = (y & s) ? 1 : 0;
    d += std::uint64_t(s) * s * ((3 * rx) ^ ry);
    if (ry == 0) { // rotate the quadrant so that the curve stays continuous
      if (rx == 1) {
        x = s - 1 - (x & (s - 1)) + (x & ~(s - 1));
        y = s - 1 - (y & (s - 1)) + (y & ~(s - 1));
      }
      std::swap(x, y);
    }
  }
  return d;
}
} // namespace

std::vector<int> curve_order(const PackingRecord& p, double cell) {
  const int n = static_cast<int>(p.position.cols());
  const int cx = std::max(1, int(std::floor(p.lx / cell))),
            cy = std::max(1, int(std::floor(p.ly / cell)));
  int order = 1;
  while ((1 << order) < std::max(cx, cy))
    ++order;
  // The halves across the longer side and the seams' layers (the header).
  const int axis = p.lx >= p.ly ? 0 : 1;
  const double length = axis == 0 ? p.lx : p.ly;
  const double layer = n > 0 ? seam_layer_width(p.radius) : 0.0;
  std::vector<std::uint64_t> key(n);
  std::vector<int> part(n), step(n); // step: the seam disks' distance to the seam in half cells
  for (int i = 0; i < n; ++i) {
    const auto ix = std::min(cx - 1, int(wrap(p.position(0, i), p.lx) / p.lx * cx));
    const auto iy = std::min(cy - 1, int(wrap(p.position(1, i), p.ly) / p.ly * cy));
    key[i] = hilbert_index(std::uint32_t(ix), std::uint32_t(iy), order);
    const double u = wrap(p.position(axis, i), length);
    const bool second = u >= 0.5 * length;
    const double to_seam =
        second ? std::min(u - 0.5 * length, length - u) : std::min(u, 0.5 * length - u);
    const bool seam = to_seam < layer;
    part[i] = second ? (seam ? 2 : 3) : (seam ? 1 : 0);
    // Nearest the seam nearest the block's middle: decreasing in the first half, increasing
    // in the second.
    const int steps = seam ? int(std::floor(to_seam / (0.5 * cell))) : 0;
    step[i] = second ? steps : -steps;
  }
  std::vector<int> new_index(n);
  const int half = n / 2;
  for (const auto& [begin, end] : {std::pair{0, half}, std::pair{half, n}}) {
    std::vector<int> old(end - begin); // old indices of this block, in the new order
    std::iota(old.begin(), old.end(), begin);
    std::stable_sort(old.begin(), old.end(), [&](int a, int b) {
      if (part[a] != part[b]) return part[a] < part[b];
      return step[a] != step[b] ? step[a] < step[b] : key[a] < key[b];
    });
    for (int k = 0; k < end - begin; ++k)
      new_index[old[k]] = begin + k;
  }
  return new_index;
}

void permute(PackingRecord& p, const std::vector<int>& new_index) {
  const int n = static_cast<int>(p.position.cols());
  if (int(new_index.size()) != n) throw std::logic_error("permute: size");
  const auto move_columns = [&](auto& a) {
    if (a.size() == 0) return;
    auto b = a;
    for (int i = 0; i < n; ++i)
      b.col(new_index[i]) = a.col(i);
    a = b;
  };
  move_columns(p.position);
  move_columns(p.velocity);
  const auto move_entries = [&](Eigen::ArrayXd& a) {
    if (a.size() == 0) return;
    Eigen::ArrayXd b(n);
    for (int i = 0; i < n; ++i)
      b[new_index[i]] = a[i];
    a = b;
  };
  move_entries(p.omega);
  move_entries(p.radius);
  // Pairs: relabel, restore i < j (history unchanged: s is symmetric, see the header), re-sort.
  std::vector<std::pair<Pair, double>> list(p.pairs.size());
  for (std::size_t k = 0; k < p.pairs.size(); ++k) {
    int i = new_index[p.pairs[k].i], j = new_index[p.pairs[k].j];
    if (i > j) std::swap(i, j);
    list[k] = {Pair{i, j}, p.history.empty() ? 0.0 : p.history[k]};
  }
  std::sort(list.begin(), list.end(), [](const auto& a, const auto& b) {
    return a.first.i != b.first.i ? a.first.i < b.first.i : a.first.j < b.first.j;
  });
  for (std::size_t k = 0; k < list.size(); ++k) {
    p.pairs[k] = list[k].first;
    if (!p.history.empty()) p.history[k] = list[k].second;
  }
}

void order_along_curve(PackingRecord& p, double cell) {
  permute(p, curve_order(p, cell));
}

} // namespace granudiff
