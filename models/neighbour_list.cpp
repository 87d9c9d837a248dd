#include "models/neighbour_list.hpp"
#include "src/core/threads.hpp"

#include "models/contact_geometry.hpp"
#include "src/core/errors.hpp"
#include "src/core/prefault.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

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
  std::vector<Pair>& fresh = spare_pairs_;
  const bool indexed = state.pair_index.matches(state.size(), state.pairs);
  find_pairs(state.position, radius, indexed ? state.pair_index.row_start.data() : nullptr, fresh);
  if (keep_history) {
    // Both lists are sorted by (i, j): each new pair takes the old pair's history (0 for a pair
    // not listed before), by a merge over contiguous ranges of the new list, one per thread, each
    // from the first old pair not before its first (a binary search): the same on any split.
    std::vector<double>& history = spare_history_;
    resize_for_overwrite(history, fresh.size());
    const std::vector<Pair>& old_pairs = state.pairs.list();
    const bool had = state.history.size() == old_pairs.size();
    const auto before = [](const Pair& a, const Pair& b) {
      return a.i < b.i || (a.i == b.i && a.j < b.j);
    };
    const long np = static_cast<long>(fresh.size());
    const int parts = runs_threaded(np) ? thread_count() : 1;
    for_each_part(parts, [&](int part) {
      const std::size_t k0 = static_cast<std::size_t>(np * part / parts);
      const std::size_t k1 = static_cast<std::size_t>(np * (part + 1) / parts);
      if (!had) {
        std::fill(history.begin() + k0, history.begin() + k1, 0.0);
        return;
      }
      if (k0 == k1) return;
      std::size_t old = static_cast<std::size_t>(
          std::lower_bound(old_pairs.begin(), old_pairs.end(), fresh[k0], before) -
          old_pairs.begin());
      for (std::size_t k = k0; k < k1; ++k) {
        const Pair& p = fresh[k];
        while (old < old_pairs.size() && before(old_pairs[old], p))
          ++old;
        const bool listed =
            old < old_pairs.size() && old_pairs[old].i == p.i && old_pairs[old].j == p.j;
        history[k] = listed ? state.history[old] : 0.0;
      }
    });
    state.history.swap(history); // the old history: the next build's buffer
  }
  spare_pairs_ = state.pairs.exchange(std::move(fresh)); // the old list: the next build's buffer
  build_pair_index(state.pairs, state.position, box_, images_hold(), state.pair_index);
  reference_ = state.position;
  ++builds_;
}

void NeighbourList::find_pairs(const Eigen::Array2Xd& position, const Eigen::ArrayXd& radius,
                               const std::int32_t* previous_rows, std::vector<Pair>& out) {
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
  const bool periodic = box_.periodic;
  auto cell_of = [&, periodic](int i, int& cx, int& cy) {
    const double x = periodic ? wrap(position(0, i), wx) : position(0, i) - x0;
    const double y = periodic ? wrap(position(1, i), wy) : position(1, i) - y0;
    cx = std::min(ncx - 1, static_cast<int>(x / wx * ncx));
    cy = std::min(ncy - 1, static_cast<int>(y / wy * ncy));
  };

  // Counting sort of disks into cells: cell[i] is disk i's, and cell c's disks are
  // members[start[c] .. start[c + 1]).
  const int cells = ncx * ncy;
  std::vector<int>& cell = cell_;
  std::vector<int>& start = cell_start_;
  std::vector<int>& members = members_;
  resize_for_overwrite(cell, n);
  resize_for_overwrite(members, n);
  start.assign(cells + 1, 0);
  for (int i = 0; i < n; ++i) {
    int cx, cy;
    cell_of(i, cx, cy);
    cell[i] = cx + ncx * cy;
    ++start[cell[i] + 1];
  }
  for (int c = 0; c < cells; ++c)
    start[c + 1] += start[c];
  for (int i = 0; i < n; ++i) // start[c] moves on to start[c + 1] ...
    members[start[cell[i]]++] = i;
  for (int c = cells - 1; c > 0; --c) // ... and back
    start[c] = start[c - 1];
  start[0] = 0;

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
  // list is the same, sorted by (i, j), on any thread count. Part p is written into `out` from
  // base[p], with room for the previous list's pairs of its disks and 1/16 more (3 a disk
  // without a previous list); a part that outgrows its room goes on in a vector of its own.
  // The parts are then moved down to follow each other, in `out` alone (README "Memory").
  const int ranges = runs_threaded(n) ? thread_count() : 1;
  const auto first_of = [n, ranges](int part) {
    return static_cast<int>(static_cast<long>(n) * part / ranges);
  };
  std::vector<std::size_t> base(ranges + 1, 0), found(ranges, 0);
  for (int part = 0; part < ranges; ++part) {
    const int d0 = first_of(part), d1 = first_of(part + 1);
    const std::size_t expect = previous_rows ? std::size_t(previous_rows[d1] - previous_rows[d0])
                                             : std::size_t(3) * (d1 - d0);
    base[part + 1] = base[part] + expect + expect / 16 + 64;
  }
  if (out.capacity() < base[ranges]) { // the old buffer freed first: never both held
    std::vector<Pair>().swap(out);
    reserve_mapped(out, base[ranges]);
  }
  out.resize(base[ranges]); // writes only what lies past the buffer's last list
  std::vector<std::vector<Pair>> beyond(ranges);
  // Disk i's candidates are the disks of its cell and the neighbouring ones; each is written
  // into `partners` and counted when listed (no branch on the test, which is a coin toss).
  const double* x = position.data();
  const double* rad = radius.data();
  const double skin = skin_, lx = box_.lx, ly = box_.ly, inv_lx = 1 / lx, inv_ly = 1 / ly;
  Pair* list = out.data();
  const auto find_range = [&, x, rad, skin, lx, ly, inv_lx, inv_ly, periodic, list](int part) {
    Pair* const slot = list + base[part];
    const std::size_t room = base[part + 1] - base[part];
    std::size_t written = 0;
    const auto add = [&](Pair p) {
      if (written < room)
        slot[written++] = p;
      else
        beyond[part].push_back(p);
    };
    std::vector<int> partners(64);
    for (int i = first_of(part); i < first_of(part + 1); ++i) {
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
            // separation()'s, with the image from the box's inverse (the same list)
            double dx = xi - x[2 * j], dy = yi - x[2 * j + 1];
            if (periodic) {
              dx = nearest_image(dx, lx, inv_lx);
              dy = nearest_image(dy, ly, inv_ly);
            }
            const double cut = ri + rad[j] + skin;
            out[count] = j;
            count += (j > i) & (dx * dx + dy * dy < cut * cut);
          }
        }
      }
      std::sort(partners.begin(), partners.begin() + count);
      for (int q = 0; q < count; ++q)
        add({i, partners[q]});
    }
    found[part] = written;
  };
  for_each_part(ranges, find_range);
  const bool outgrown =
      std::any_of(beyond.begin(), beyond.end(), [](const auto& b) { return !b.empty(); });
  if (outgrown) { // rare: joined in a new buffer
    std::vector<Pair> joined;
    for (int part = 0; part < ranges; ++part) {
      joined.insert(joined.end(), list + base[part], list + base[part] + found[part]);
      joined.insert(joined.end(), beyond[part].begin(), beyond[part].end());
    }
    out.swap(joined);
    return;
  }
  std::size_t end = found[0];
  for (int part = 1; part < ranges; ++part) {
    std::memmove(list + end, list + base[part], found[part] * sizeof(Pair));
    end += found[part];
  }
  out.resize(end);
}

} // namespace granudiff
