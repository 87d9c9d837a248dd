#include "models/neighbour_list.hpp"
#include "src/core/threads.hpp"

#include "models/contact_geometry.hpp"
#include "src/core/errors.hpp"
#include "src/core/prefault.hpp"

#include <algorithm>
#include <cmath>

namespace granudiff {

NeighbourList::NeighbourList(const Box& box, const Eigen::ArrayXd& radius, double skin)
    : box_(box), skin_(skin), max_radius_(radius.maxCoeff()) {}

bool NeighbourList::refresh(State& state, const Eigen::ArrayXd& radius, bool keep_history,
                            const OwnedRanges& owners) {
  const int n = state.size();
  const SkinCheck skin = check(n);
  long beyond = 0;
  if (skin.reference) {
    const double* x = state.position.data();
    for_owned_disks(owners, n, [&beyond, x, skin](int first, int last) {
      const long count = skin.count_beyond(x, first, last);
#pragma omp atomic
      beyond += count;
    });
  }
  return refresh_counted(state, radius, keep_history, beyond);
}

bool NeighbourList::refresh_counted(State& state, const Eigen::ArrayXd& radius, bool keep_history,
                                    long beyond) {
  if (beyond == 0 && check(state.size()).reference) return false;
  rebuild(state, radius, keep_history);
  return true;
}

void NeighbourList::rebuild(State& state, const Eigen::ArrayXd& radius, bool keep_history) {
  std::vector<Pair> fresh = find_pairs(state.position, radius);
  if (keep_history) {
    // Both lists are sorted by (i, j): each new pair takes the old pair's history (0 for a pair
    // not listed before), by a merge over contiguous ranges of the new list, one per thread, each
    // from the first old pair not before its first (a binary search): the same on any split.
    std::vector<double> history = mapped_vector(fresh.size(), 0.0);
    const std::vector<Pair>& old_pairs = state.pairs.list();
    const bool had = state.history.size() == old_pairs.size();
    const auto before = [](const Pair& a, const Pair& b) {
      return a.i < b.i || (a.i == b.i && a.j < b.j);
    };
    const long np = static_cast<long>(fresh.size());
    const int parts = had && runs_threaded(np) ? thread_count() : 1;
    for_each_part(parts, [&](int part) {
      const std::size_t k0 = static_cast<std::size_t>(np * part / parts);
      const std::size_t k1 = static_cast<std::size_t>(np * (part + 1) / parts);
      if (!had || k0 == k1) return;
      std::size_t old = static_cast<std::size_t>(
          std::lower_bound(old_pairs.begin(), old_pairs.end(), fresh[k0], before) -
          old_pairs.begin());
      for (std::size_t k = k0; k < k1; ++k) {
        const Pair& p = fresh[k];
        while (old < old_pairs.size() && before(old_pairs[old], p))
          ++old;
        if (old < old_pairs.size() && old_pairs[old].i == p.i && old_pairs[old].j == p.j)
          history[k] = state.history[old];
      }
    });
    state.history = std::move(history);
  }
  state.pairs = std::move(fresh);
  build_pair_index(state.pairs, state.position, box_, images_hold(), state.pair_index);
  reference_ = state.position;
  ++builds_;
}

std::vector<Pair> NeighbourList::find_pairs(const Eigen::Array2Xd& position,
                                            const Eigen::ArrayXd& radius) const {
  // A blow-up between two stability checks reaches the list first: non-finite positions have no
  // cell (indexing one would be undefined behaviour), so stop here as the check would.
  if (!position.allFinite())
    throw UnstableRun("unstable run: non-finite positions at a neighbour-list rebuild; reduce "
                      "integrator.dt");
  const int n = static_cast<int>(position.cols());
  const double range = 2 * max_radius_ + skin_;
  // Cell coordinates: folded into the box when periodic, else relative to the bounding box.
  double x0 = 0, y0 = 0, wx = box_.lx, wy = box_.ly;
  if (!box_.periodic) {
    x0 = position.row(0).minCoeff();
    y0 = position.row(1).minCoeff();
    wx = position.row(0).maxCoeff() - x0 + 1e-9;
    wy = position.row(1).maxCoeff() - y0 + 1e-9;
  }
  int ncx = std::max(1, static_cast<int>(wx / range));
  int ncy = std::max(1, static_cast<int>(wy / range));
  // Open scenes can spread far: keep the grid O(N) by coarsening (cells only grow).
  while (static_cast<long>(ncx) * ncy > 4L * n + 16)
    ncx = std::max(1, ncx / 2), ncy = std::max(1, ncy / 2);
  auto cell_of = [&](int i, int& cx, int& cy) {
    const double x = box_.periodic ? wrap(position(0, i), wx) : position(0, i) - x0;
    const double y = box_.periodic ? wrap(position(1, i), wy) : position(1, i) - y0;
    cx = std::min(ncx - 1, static_cast<int>(x / wx * ncx));
    cy = std::min(ncy - 1, static_cast<int>(y / wy * ncy));
  };

  // Counting sort of disks into cells (this and every array below allocated anew at each build,
  // its pages mapped at once: src/core/prefault.hpp).
  std::vector<int> cell = mapped_vector(n, 0), start = mapped_vector(ncx * ncy + 1, 0);
  std::vector<int> members = mapped_vector(n, 0);
  for (int i = 0; i < n; ++i) {
    int cx, cy;
    cell_of(i, cx, cy);
    cell[i] = cx + ncx * cy;
    ++start[cell[i] + 1];
  }
  for (int c = 0; c < ncx * ncy; ++c)
    start[c + 1] += start[c];
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (int i = 0; i < n; ++i)
      members[fill[cell[i]]++] = i;
  }

  // Neighbouring cell indices along one axis, without repeats (a periodic axis with fewer
  // than three cells would otherwise visit a cell twice).
  auto axis_neighbours = [&](int c, int nc, bool periodic, int out[3]) {
    int k = 0;
    for (int d = -1; d <= 1; ++d) {
      int m = c + d;
      if (periodic)
        m = (m + nc) % nc;
      else if (m < 0 || m >= nc)
        continue;
      if (std::find(out, out + k, m) == out + k) out[k++] = m;
    }
    return k;
  };

  // The disks in contiguous ranges of i, one per thread, whose lists are joined in order: the
  // list is the same, sorted by (i, j), on any thread count.
  const int ranges = runs_threaded(n) ? thread_count() : 1;
  std::vector<std::vector<Pair>> parts(ranges);
  // Disk i's candidates are the disks of its cell and the neighbouring ones; each is written
  // into `partners` and counted when listed (no branch on the test, which is a coin toss).
  const double* x = position.data();
  const double* rad = radius.data();
  const double skin = skin_, lx = box_.lx, ly = box_.ly;
  const bool periodic = box_.periodic;
  const auto find_range = [&, x, rad, skin, lx, ly, periodic](int part) {
    // Part 0 becomes the list: it is reserved for the whole of it (the other parts are appended).
    std::vector<Pair>& pairs = parts[part];
    reserve_mapped(pairs, static_cast<std::size_t>(3) * n / (part == 0 ? 1 : ranges) + 16);
    std::vector<int> partners(64);
    const int first = static_cast<int>(static_cast<long>(n) * part / ranges);
    const int last = static_cast<int>(static_cast<long>(n) * (part + 1) / ranges);
    for (int i = first; i < last; ++i) {
      const int cx = cell[i] % ncx, cy = cell[i] / ncx;
      int xs[3], ys[3];
      const int nxs = axis_neighbours(cx, ncx, periodic, xs);
      const int nys = axis_neighbours(cy, ncy, periodic, ys);
      const double xi = x[2 * i], yi = x[2 * i + 1], ri = rad[i];
      int count = 0;
      for (int b = 0; b < nys; ++b) {
        // The row's cells in runs of consecutive indices, each one range of `members` (one run
        // of three cells away from a periodic edge).
        for (int a = 0; a < nxs;) {
          const int c0 = xs[a] + ncx * ys[b];
          int c1 = c0 + 1;
          for (++a; a < nxs && xs[a] + ncx * ys[b] == c1; ++a)
            ++c1;
          const int k0 = start[c0], k1 = start[c1];
          if (count + (k1 - k0) > static_cast<int>(partners.size()))
            partners.resize(2 * (count + k1 - k0));
          int* out = partners.data();
          for (int k = k0; k < k1; ++k) {
            const int j = members[k];
            // separation(): the same expressions, so the same list
            double dx = xi - x[2 * j], dy = yi - x[2 * j + 1];
            if (periodic) {
              dx -= lx * round_to_integer(dx / lx);
              dy -= ly * round_to_integer(dy / ly);
            }
            const double cut = ri + rad[j] + skin;
            out[count] = j;
            count += (j > i) & (dx * dx + dy * dy < cut * cut);
          }
        }
      }
      std::sort(partners.begin(), partners.begin() + count);
      for (int q = 0; q < count; ++q)
        pairs.push_back({i, partners[q]});
    }
  };
  for_each_part(ranges, find_range);
  std::vector<Pair> pairs = std::move(parts[0]); // one thread: the list itself, no copy
  for (std::size_t part = 1; part < parts.size(); ++part)
    pairs.insert(pairs.end(), parts[part].begin(), parts[part].end());
  return pairs;
}

} // namespace granudiff
