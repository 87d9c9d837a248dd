#include "src/protocols/tile.hpp"

#include "src/core/box.hpp"
#include "src/core/errors.hpp"
#include "src/protocols/reorder.hpp"

#include <algorithm>
#include <cmath>
#include <regex>

namespace granudiff {

std::pair<int, int> parse_copies(const std::string& text) {
  static const std::regex form("([0-9]{1,6})x([0-9]{1,6})");
  std::smatch m;
  if (std::regex_match(text, m, form)) {
    const int a = std::stoi(m[1]), b = std::stoi(m[2]);
    if (a >= 1 && b >= 1) return {a, b};
  }
  throw InputError("--copies", "\"" + text + "\"",
                   "must be AxB with integers A, B >= 1 (copies along x and y), e.g. 2x5");
}

PackingRecord tile_packing(const PackingRecord& p, int ax, int by) {
  const int n = static_cast<int>(p.position.cols());
  if (n % 2 != 0)
    throw InputError("packing", std::to_string(n) + " disks",
                     "tile needs an even N (small disks are the first half)");
  const int h = n / 2, copies = ax * by;
  const long long total = static_cast<long long>(n) * copies;
  if (total > 2000000000LL)
    throw InputError("--copies", std::to_string(ax) + "x" + std::to_string(by),
                     "gives more than 2e9 disks");
  const int nt = static_cast<int>(total), ht = nt / 2;
  const auto index = [&](int c, int i) { return i < h ? c * h + i : ht + c * h + (i - h); };
  PackingRecord t;
  t.lx = ax * p.lx;
  t.ly = by * p.ly;
  t.position.resize(2, nt);
  t.radius.resize(nt);
  const bool moving = p.velocity.size() > 0;
  if (moving) {
    t.velocity.resize(2, nt);
    t.omega.resize(nt);
  }
  for (int b = 0; b < by; ++b)
    for (int a = 0; a < ax; ++a) {
      const int c = a + ax * b;
      for (int i = 0; i < n; ++i) {
        const int k = index(c, i);
        t.position(0, k) = wrap(p.position(0, i), p.lx) + a * p.lx;
        t.position(1, k) = wrap(p.position(1, i), p.ly) + b * p.ly;
        t.radius[k] = p.radius[i];
        if (moving) {
          t.velocity.col(k) = p.velocity.col(i);
          t.omega[k] = p.omega[i];
        }
      }
    }
  t.pairs.reserve(p.pairs.size() * copies);
  t.history.reserve(p.pairs.size() * copies);
  std::vector<std::pair<Pair, double>> list;
  list.reserve(p.pairs.size() * copies);
  for (std::size_t q = 0; q < p.pairs.size(); ++q) {
    const int i = p.pairs[q].i, j = p.pairs[q].j;
    // Minimum-image offset of j's image next to i, in boxes.
    const double dx = wrap(p.position(0, i), p.lx) - wrap(p.position(0, j), p.lx);
    const double dy = wrap(p.position(1, i), p.ly) - wrap(p.position(1, j), p.ly);
    const int kx = static_cast<int>(std::nearbyint(dx / p.lx));
    const int ky = static_cast<int>(std::nearbyint(dy / p.ly));
    const double s = p.history.empty() ? 0.0 : p.history[q];
    for (int b = 0; b < by; ++b)
      for (int a = 0; a < ax; ++a) {
        const int aj = ((a + kx) % ax + ax) % ax, bj = ((b + ky) % by + by) % by;
        int ti = index(a + ax * b, i), tj = index(aj + ax * bj, j);
        if (ti > tj) std::swap(ti, tj); // s is symmetric in i, j: no sign change
        list.push_back({Pair{ti, tj}, s});
      }
  }
  std::sort(list.begin(), list.end(), [](const auto& x, const auto& y) {
    return x.first.i != y.first.i ? x.first.i < y.first.i : x.first.j < y.first.j;
  });
  for (const auto& [pair, s] : list) {
    t.pairs.push_back(pair);
    t.history.push_back(s);
  }
  // Intensive measures are the original's (see the header); provenance is the caller's.
  t.phi = p.phi;
  t.pressure = p.pressure;
  t.contact_number = p.contact_number;
  t.energy = p.energy;
  t.force_residual = p.force_residual;
  t.max_overlap = p.max_overlap;
  t.seed = p.seed;
  t.compression_steps = p.compression_steps;
  t.relaxation_steps = p.relaxation_steps;
  t.preparation_key =
      p.preparation_key + "tile.copies=" + std::to_string(ax) + "x" + std::to_string(by) + ";";
  t.time = p.time;
  t.step = p.step;
  order_along_curve(t);
  return t;
}

} // namespace granudiff
