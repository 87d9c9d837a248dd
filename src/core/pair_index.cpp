#include "src/core/pair_index.hpp"
#include "src/core/prefault.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <limits>

namespace granudiff {

void build_pair_index(const PairList& pairs, const Eigen::Array2Xd& position, const Box& box,
                      bool images_valid, PairIndex& index) {
  const int n = static_cast<int>(position.cols());
  index.row_start.assign(n + 1, 0);
  index.column_start.assign(n + 1, 0);
  for (const Pair& p : pairs)
    ++index.row_start[p.i + 1], ++index.column_start[p.j + 1];
  for (int d = 0; d < n; ++d) {
    index.row_start[d + 1] += index.row_start[d];
    index.column_start[d + 1] += index.column_start[d];
  }

  index.image.clear();
  if (images_valid && box.periodic && n < kStoredImagesMaxDisks) {
    resize_for_overwrite(index.image, 2 * pairs.size()); // every pair's, or cleared below
    const double inv_lx = 1 / box.lx, inv_ly = 1 / box.ly;
    constexpr double limit = std::numeric_limits<std::int16_t>::max();
    // Each pair on its own, over contiguous ranges of the list, one per thread.
    const long np = static_cast<long>(pairs.size());
    const int parts = runs_threaded(np) ? thread_count() : 1;
    std::vector<char> fits(parts, 1);
    for_each_part(parts, [&](int part) {
      for (long k = np * part / parts; k < np * (part + 1) / parts; ++k) {
        const int i = pairs[k].i, j = pairs[k].j;
        // The expressions of the pair loop's minimum image, so lx * count is its very shift.
        const double cx = round_to_integer((position(0, i) - position(0, j)) * inv_lx);
        const double cy = round_to_integer((position(1, i) - position(1, j)) * inv_ly);
        if (std::abs(cx) > limit || std::abs(cy) > limit) {
          fits[part] = 0;
          return;
        }
        index.image[2 * k] = static_cast<std::int16_t>(cx);
        index.image[2 * k + 1] = static_cast<std::int16_t>(cy);
      }
    });
    if (std::find(fits.begin(), fits.end(), 0) != fits.end())
      index.image.clear(); // the loop rounds instead (pair_index.hpp)
  }
  index.image_lx = box.lx;
  index.image_ly = box.ly;
  index.pairs_id = pairs.id();
}

std::vector<int> radius_runs(const Eigen::ArrayXd& radius) {
  const int n = static_cast<int>(radius.size());
  std::vector<int> starts{0};
  for (int d = 1; d < n; ++d)
    if (radius[d] != radius[d - 1]) starts.push_back(d);
  starts.push_back(n);
  return starts;
}

void owned_ranges(const PairIndex& index, const Eigen::ArrayXd& radius, int threads,
                  OwnedRanges& out) {
  const int n = static_cast<int>(radius.size());
  if (index.pairs_id != 0 && out.pairs_id == index.pairs_id && out.radius == radius.data() &&
      out.disks == n && out.threads == threads)
    return;
  out.pairs_id = index.pairs_id, out.radius = radius.data(), out.disks = n;
  out.incoming.built = false;
  out.threads = threads;
  out.block_start = radius_runs(radius);
  out.radius_by_block = runs_are_species_blocks(out.block_start);
  if (!out.radius_by_block) out.block_start = {0, n};
  const int blocks = static_cast<int>(out.block_start.size()) - 1;
  out.block_radii = {};
  for (int b = 0; b < kMaxSpeciesBlocks; ++b) {
    out.block_radii.start[b] = b < blocks ? out.block_start[b] : INT_MAX;
    out.block_radii.radius[b] = b < blocks && out.radius_by_block ? radius[out.block_start[b]] : 0;
  }
  const auto entries = [&](int d) {
    return std::int64_t(index.row_start[d]) + index.column_start[d];
  };
  out.bounds.assign(blocks * (threads + 1), 0);
  for (int b = 0; b < blocks; ++b) {
    const int m0 = out.block_start[b], m1 = out.block_start[b + 1];
    int* bound = out.bounds.data() + b * (threads + 1);
    for (int t = 0; t <= threads; ++t)
      bound[t] = t == 0 ? m0 : m1;
    const std::int64_t first = entries(m0), total = entries(m1) - first;
    int t = 1;
    for (int d = m0 + kDiskBlock; d < m1 && t < threads; d += kDiskBlock)
      while (t < threads && (entries(d) - first) * threads >= total * t) // d ends range t - 1
        bound[t++] = d;
  }
}

void build_incoming(const OwnedRanges& r, const PairIndex& index, const Pair* pairs, int t,
                    IncomingPairs& out) {
  const int blocks = static_cast<int>(r.block_start.size()) - 1;
  std::vector<std::int32_t>& ids = out.ids[t];
  std::vector<std::int32_t>& starts = out.starts[t];
  ids.clear();
  starts.assign(1, 0);
  int foreign = 0; // start of the disks since t's last segment
  for (int s = 0; s < blocks; ++s) {
    // The rows of the other threads' disks [foreign, t's segment in block s): contiguous pairs,
    // in increasing pair order.
    for (int k = index.row_start[foreign]; k < index.row_start[std::max(foreign, r.start(s, t))];
         ++k)
      if (r.owns(t, pairs[k].j)) ids.push_back(k);
    starts.push_back(static_cast<std::int32_t>(ids.size()));
    foreign = r.start(s, t + 1);
  }
}

} // namespace granudiff
