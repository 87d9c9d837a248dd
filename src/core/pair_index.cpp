#include "src/core/pair_index.hpp"

#include "src/core/state.hpp"

namespace granudiff {

void build_pair_index(const std::vector<Pair>& pairs, int n, PairIndex& index) {
  index.row_start.assign(n + 1, 0);
  index.column_start.assign(n + 1, 0);
  for (const Pair& p : pairs)
    ++index.row_start[p.i + 1], ++index.column_start[p.j + 1];
  for (int d = 0; d < n; ++d) {
    index.row_start[d + 1] += index.row_start[d];
    index.column_start[d + 1] += index.column_start[d];
  }
  index.column_pair.resize(pairs.size());
  std::vector<std::int32_t> fill(index.column_start.begin(), index.column_start.end() - 1);
  index.fingerprint = 0;
  for (std::size_t k = 0; k < pairs.size(); ++k) { // increasing k: each column stays sorted
    index.column_pair[fill[pairs[k].j]++] = static_cast<std::int32_t>(k);
    index.fingerprint += pair_fingerprint(k, pairs[k].i, pairs[k].j);
  }
}

} // namespace granudiff
