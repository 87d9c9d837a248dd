#pragma once
// Per-disk index of a pair list sorted by (i, j), built with the list: the pairs that involve
// disk d, in increasing pair order. Forces are summed per disk by walking it, so the sum order
// is that of the list and never depends on how many threads computed the pair terms.
//   as i: pairs[row_start[d] .. row_start[d + 1])             (contiguous, the list is sorted by i)
//   as j: pairs[column_pair[c]], c in [column_start[d], column_start[d + 1])   (increasing)
// Every pair with j == d comes before every pair with i == d (i < j), so "the j entries, then
// the i entries" is increasing pair order.
#include <cstdint>
#include <vector>

namespace granudiff {

struct Pair; // src/core/state.hpp

// A fingerprint of a pair list: the sum over k of a 64-bit mix of (k, i, j). The pair loop adds
// it up as it reads the pairs (order-free, so any thread count gives the same value) and uses
// the index only when the sum equals the one the index was built for: a State whose pairs were
// replaced (read from a file, copied without their index) is never summed with a stale index.
inline std::uint64_t pair_fingerprint(std::size_t k, std::int32_t i, std::int32_t j) {
  std::uint64_t z = ((static_cast<std::uint64_t>(static_cast<std::uint32_t>(i)) << 32) |
                     static_cast<std::uint32_t>(j)) +
                    0x9e3779b97f4a7c15ULL * (k + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL; // splitmix64's finaliser
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

struct PairIndex {
  std::vector<std::int32_t> row_start;    // n + 1
  std::vector<std::int32_t> column_start; // n + 1
  std::vector<std::int32_t> column_pair;  // one per pair
  std::uint64_t fingerprint = 0;          // of the pairs it was built for

  // True when built for `pairs` pairs over n disks with this fingerprint.
  bool matches(int n, std::size_t pairs, std::uint64_t print) const {
    return static_cast<int>(row_start.size()) == n + 1 && column_pair.size() == pairs &&
           static_cast<std::size_t>(row_start[n]) == pairs && fingerprint == print;
  }
};

// Builds `index` for `pairs` (sorted by (i, j), i < j) over n disks. O(n + pairs), serial: it
// runs once per list rebuild.
void build_pair_index(const std::vector<Pair>& pairs, int n, PairIndex& index);

} // namespace granudiff
