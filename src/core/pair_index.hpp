#pragma once
// What the pair loop reads besides the pairs, built with a pair list sorted by (i, j):
//  - the per-disk counts: disk d's pairs as i are pairs[row_start[d] .. row_start[d + 1])
//    (contiguous, the list is sorted by i); column_start[d + 1] - column_start[d] pairs have
//    j == d. Forces are summed per disk in increasing pair order, so the sum never depends on
//    how many threads computed the pair terms; every pair with j == d comes before every pair
//    with i == d (i < j), so "the j pairs, then the i pairs" is increasing pair order.
//  - in a periodic box, each pair's image shift: x_i - x_j - image[k] is the minimum-image
//    separation. Positions are unwrapped and no disk moves more than skin / 2 between two builds
//    of the list, so a listed pair's separation stays below 2 R_max + 2 skin; while that is
//    less than half the box on each axis the minimum image cannot change before the next build,
//    and the shift is the same number lx * nearest_integer(dx / lx) the loop would compute.
//    Stored as the two image counts nearest_integer(dx / lx), nearest_integer(dy / ly) in 16 bits
//    (4 bytes a pair instead of 16 for two doubles): lx * count is then that very double. A pair
//    whose count does not fit (disks 32768 box lengths apart: unwrapped positions of a very long
//    run) stores no shifts at all, and the loop rounds, which gives the same value. Nor does
//    a state of kStoredImagesMaxDisks disks or more: there the pair loop waits on memory, and
//    the 4 bytes a pair cost more than the rounding they save (studies/bench/PROFILE.md,
//    round seventeen).
// Tied to its list by the list's id (src/core/pair_list.hpp) and to the box by its lengths.
#include "src/core/box.hpp"
#include "src/core/pair_list.hpp"
#include "src/core/threads.hpp"

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace granudiff {

struct PairIndex {
  std::vector<std::int32_t> row_start;    // n + 1: pairs with i < d
  std::vector<std::int32_t> column_start; // n + 1: pairs with j < d
  std::vector<std::int16_t> image;        // 2 per pair (x, y image counts); empty: none stored
  double image_lx = 0, image_ly = 0;      // the box the shifts are for
  std::uint64_t pairs_id = 0;             // PairList::id() of the pairs it was built for

  // True when built for these pairs over n disks (O(1)).
  bool matches(int n, const PairList& pairs) const {
    return pairs_id == pairs.id() && static_cast<int>(row_start.size()) == n + 1 &&
           static_cast<std::size_t>(row_start.back()) == pairs.size();
  }
  // The shifts of pair k (meaningful when has_images): box length times image count.
  double shift_x(std::size_t k) const { return image_lx * image[2 * k]; }
  double shift_y(std::size_t k) const { return image_ly * image[2 * k + 1]; }
  // True when it holds image shifts for this box.
  bool has_images(const Box& box) const {
    return !image.empty() && image_lx == box.lx && image_ly == box.ly;
  }
};

// Disks per block of the pair loop's virial sum and per unit of its thread segments: segments
// start at whole blocks from their species block's start, so the blocks and their sums are the
// same on any thread count.
constexpr int kDiskBlock = 64;

// The disks each thread owns in the pair loop (models/disk_model.hpp). The disks form species
// blocks, runs of equal radius in index order, each numbered along the same space-filling curve
// (src/protocols/reorder.hpp); more than kMaxSpeciesBlocks runs count as one block. Thread t owns
// the segment [start(b, t), start(b, t + 1)) of every block b: its share of the block's pair
// entries (a disk's pairs as i and as j), so that the segments of one thread cover about the same
// stretch of the curve, hence of the box, in every block, and few pairs join two threads. Inner
// boundaries lie at whole blocks of kDiskBlock disks from the block's start, where the virial
// sums are cut too (sum_slot), so the sums are the same on any thread count.
inline constexpr int kMaxSpeciesBlocks = 4;
// The pairs each thread computes again for its own disks (models/disk_model.hpp,
// evaluate_owned): for thread t and species block s, the pairs (i, d) with d one of t's disks and
// i in the other threads' disks between t's segment in block s - 1 (or 0) and its segment in
// block s, in increasing pair order (so each d receives its terms in increasing pair order).
// Found by a walk of those disks' rows once per list build instead of once per evaluation. Held by
// the ranges they belong to, which owned_ranges marks unbuilt whenever it recomputes them; each
// thread builds and reads its own lists.
struct IncomingPairs {
  std::vector<std::vector<std::int32_t>> ids;    // per thread: pair ids, gap after gap
  std::vector<std::vector<std::int32_t>> starts; // per thread: blocks + 1 offsets into ids
  bool built = false;                            // for the ranges that hold them
};

// The radius of each disk from its index, for disks that form at most kMaxSpeciesBlocks runs of
// equal radius (the species blocks): the pair loop computes a disk's radius with compares
// instead of a gather from the disks' radii (studies/bench/PROFILE.md, "Round twelve"). The
// value is the run's radius itself, so the same bits.
struct BlockRadii {
  int start[kMaxSpeciesBlocks] = {}; // block b's first disk (INT_MAX: no block b)
  double radius[kMaxSpeciesBlocks] = {};
  double of(int d) const {
    double r = radius[0];
    for (int b = 1; b < kMaxSpeciesBlocks; ++b)
      r = d >= start[b] ? radius[b] : r;
    return r;
  }
};

struct OwnedRanges {
  int threads = 1;
  std::vector<int> block_start; // species blocks: [block_start[b], block_start[b + 1])
  // Set when the blocks are runs of equal radius (not the one block of more runs).
  bool radius_by_block = false;
  BlockRadii block_radii;
  std::vector<int> bounds; // (threads + 1) per block
  // What they were computed for (owned_ranges recomputes them only when one differs).
  std::uint64_t pairs_id = 0;
  const double* radius = nullptr;
  int disks = -1;
  IncomingPairs incoming; // built by the pair loop on its first evaluation with these ranges
  int start(int b, int t) const { return bounds[b * (threads + 1) + t]; }
  // Whether thread t owns disk d.
  bool owns(int t, int d) const {
    for (int b = 0; b + 1 < static_cast<int>(block_start.size()); ++b)
      if (start(b, t) <= d && d < start(b, t + 1)) return true;
    return false;
  }
  // The virial slot of the kDiskBlock disks from q0 in block b, and the number of slots.
  int sum_slot(int b, int q0) const {
    int slot = 0;
    for (int c = 0; c < b; ++c)
      slot += (block_start[c + 1] - block_start[c] + kDiskBlock - 1) / kDiskBlock;
    return slot + (q0 - block_start[b]) / kDiskBlock;
  }
  int sum_slots() const {
    return sum_slot(static_cast<int>(block_start.size()) - 1, block_start.back());
  }
};

// body(first, last) over disk segments that cover [0, n) once: on threads > 1 threads, each thread
// its own segments of `r` (so that a per-disk pass touches the disks whose forces that thread
// summed, and the disks' data stay in its core's cache; studies/bench/PROFILE.md, "Round six");
// else, or when `r` is not for n disks (no evaluation yet), parallel_for's split of [0, n).
// Each disk's update must be independent of the others', so every split gives the same bits.
template <class Body> inline void for_owned_disks(const OwnedRanges& r, int n, Body&& body) {
  if (r.threads > 1 && r.disks == n && runs_threaded(n)) {
    const int blocks = static_cast<int>(r.block_start.size()) - 1;
    // Part t on thread t (a team smaller than asked for still covers every part).
    for_each_part(r.threads, [&](int t) {
      auto local = body;
      for (int b = 0; b < blocks; ++b)
        if (r.start(b, t) < r.start(b, t + 1)) local(r.start(b, t), r.start(b, t + 1));
    });
    return;
  }
  const int parts = runs_threaded(n) ? thread_count() : 1;
  for_each_part(parts, [&](int part) {
    auto local = body;
    local(static_cast<int>(static_cast<long>(n) * part / parts),
          static_cast<int>(static_cast<long>(n) * (part + 1) / parts));
  });
}

// Thread t's lists of `out` for the ranges `r` of `index` over `pairs` (O(the other threads'
// pairs as i x blocks)); the caller has sized out.ids and out.starts to r.threads.
void build_incoming(const OwnedRanges& r, const PairIndex& index, const Pair* pairs, int t,
                    IncomingPairs& out);

// The starts of the runs of equal radius in index order, then radius.size().
std::vector<int> radius_runs(const Eigen::ArrayXd& radius);
// Whether the runs (radius_runs) are few enough to be the species blocks, whose radii the pair
// loop takes from the blocks (BlockRadii).
inline bool runs_are_species_blocks(const std::vector<int>& runs) {
  return static_cast<int>(runs.size()) - 1 <= kMaxSpeciesBlocks;
}
// The ranges of `threads` threads for the disks of radii `radius` and their pair index.
// O(n) for the species runs, then O(n / kDiskBlock); O(1) when `out` already holds them (the
// same index id, radii, disk count and threads: once per list build, not once per evaluation).
void owned_ranges(const PairIndex& index, const Eigen::ArrayXd& radius, int threads,
                  OwnedRanges& out);

constexpr int kStoredImagesMaxDisks = 100000;

// Builds `index` for `pairs` (sorted by (i, j), i < j) over the disks at `position`.
// `images_valid`: the box is periodic and large enough that the shifts hold until the next list
// build (the caller knows the skin); then the shifts are stored (below kStoredImagesMaxDisks
// disks), else `image` is left empty.
// O(n + pairs), the counts serial: it runs once per list rebuild, in the buffers it had.
void build_pair_index(const PairList& pairs, const Eigen::Array2Xd& position, const Box& box,
                      bool images_valid, PairIndex& index);

} // namespace granudiff
