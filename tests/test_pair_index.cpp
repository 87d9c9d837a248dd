// The pair list's identity (src/core/pair_list.hpp) and the index built for it
// (src/core/pair_index.hpp): a replaced pair list is never summed with a stale index.
//
// References: the index is checked against the definition (the pairs of each disk as i, and the
// count as j, found by scanning the list); the forces of a state whose pairs were replaced are
// checked against the one-thread evaluation, which sums pair by pair in list order and reads no
// per-disk index, exactly (the same additions in the same order); the image shifts against the
// minimum image of the positions (exact: the same expression), also at the largest image count
// that 16 bits hold.
#include "models/model.hpp"
#include "src/core/pair_index.hpp"
#include "src/core/threads.hpp"
#include "src/run/run_scene.hpp"
#include "src/scene/scene.hpp"
#include "tests/problems/kicked_packing.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

using namespace granudiff;
using granudiff::test::kKickedPacking;

namespace {

// Every stored shift gives exactly the minimum-image separation (the loop's own expression).
void check_stored_images(const PairList& pairs, const Eigen::Array2Xd& x, const Box& box,
                         const PairIndex& index) {
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const int i = pairs[k].i, j = pairs[k].j;
    double dx = x(0, i) - x(0, j), dy = x(1, i) - x(1, j);
    minimum_image<true>(box, dx, dy);
    CHECK(x(0, i) - x(0, j) - index.shift_x(k) == dx);
    CHECK(x(1, i) - x(1, j) - index.shift_y(k) == dy);
  }
}

} // namespace

TEST_CASE("pair list ids: a copy keeps the id, every change gives a new one", "[pairs]") {
  PairList a = std::vector<Pair>{{0, 1}, {0, 2}};
  const PairList b = a;
  CHECK(b.id() == a.id());
  PairList c = std::vector<Pair>{{0, 1}, {0, 2}}; // equal pairs, another list
  CHECK(c.id() != a.id());
  c.push_back({1, 2});
  const auto after_push = c.id();
  CHECK(after_push != b.id());
  c = std::vector<Pair>{{0, 1}};
  CHECK(c.id() != after_push);
  PairList moved = std::move(a);
  CHECK(moved.id() == b.id());
  CHECK(a.id() != b.id()); // the emptied list is not what the id named
  CHECK(a.empty());
}

TEST_CASE("pair index: definition, image shifts and ties to the list and box", "[pairs]") {
  const int n = 5;
  Eigen::Array2Xd x(2, n);
  x << 0.5, 9.7, 3.0, 10.4, 25.0, //
      1.0, 0.2, 9.9, 1.1, -3.0;
  const Box box{10.0, 10.0, true};
  const PairList pairs = std::vector<Pair>{{0, 1}, {0, 3}, {1, 2}, {1, 4}, {2, 3}, {3, 4}};
  PairIndex index;
  build_pair_index(pairs, x, box, true, index);
  REQUIRE(index.matches(n, pairs));
  for (int d = 0; d < n; ++d) {
    std::vector<int> expected, got;
    int as_j = 0;
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      if (pairs[k].i == d) expected.push_back(static_cast<int>(k));
      as_j += pairs[k].j == d;
    }
    for (int k = index.row_start[d]; k < index.row_start[d + 1]; ++k)
      got.push_back(k);
    CHECK(got == expected);
    CHECK(index.column_start[d + 1] - index.column_start[d] == as_j);
  }
  check_stored_images(pairs, x, box, index);
  for (const Pair& p : pairs) {
    double dx = x(0, p.i) - x(0, p.j), dy = x(1, p.i) - x(1, p.j);
    minimum_image<true>(box, dx, dy);
    CHECK(std::abs(dx) <= 5.0);
  }
  CHECK(index.has_images(box));
  CHECK_FALSE(index.has_images(Box{10.5, 10.0, true})); // another box: shifts not used
  const PairList other = std::vector<Pair>{{0, 1}, {0, 3}, {1, 2}, {1, 4}, {2, 4}, {3, 4}};
  CHECK_FALSE(index.matches(n, other)); // same size, other pairs
  PairIndex open;
  build_pair_index(pairs, x, box, false, open);
  CHECK(open.image.empty());
  CHECK_FALSE(open.has_images(box));
  // The same pairs in a state of kStoredImagesMaxDisks disks store none (the loop rounds), in
  // one disk fewer they do.
  for (const int disks : {kStoredImagesMaxDisks - 1, kStoredImagesMaxDisks}) {
    Eigen::Array2Xd large = Eigen::Array2Xd::Zero(2, disks);
    large.leftCols(n) = x;
    PairIndex big;
    build_pair_index(pairs, large, box, true, big);
    CHECK(big.has_images(box) == (disks < kStoredImagesMaxDisks));
  }
}

// Image shifts are stored as 16-bit image counts (src/core/pair_index.hpp): a count up to 32767
// gives the minimum-image shift exactly (lx * count, the loop's own expression); one beyond it
// (disks that far apart in unwrapped coordinates) stores no shifts, so the loop rounds itself.
TEST_CASE("pair index: image counts in 16 bits, none stored when one does not fit", "[pairs]") {
  const Box box{10.0, 10.0, true};
  const PairList pairs = std::vector<Pair>{{0, 1}, {0, 2}}; // pair 1: counts -apart, apart
  for (const double apart : {32767.0, 32768.0, -32768.0}) {
    Eigen::Array2Xd x(2, 3);
    x << 0.5, 9.7, 0.4 + apart * box.lx, //
        1.0, 0.2, 0.9 - apart * box.ly;
    PairIndex index;
    build_pair_index(pairs, x, box, true, index);
    const bool fits = std::abs(apart) <= 32767;
    CHECK(index.has_images(box) == fits);
    if (fits) check_stored_images(pairs, x, box, index);
  }
}

// The counts are computed over ranges of the list, one per thread: on 1, 2 and 3 threads, 3000
// pairs of disks up to 3 boxes apart in unwrapped coordinates; one pair that does not fit, in
// the last thread's range, leaves none stored.
TEST_CASE("pair index: image counts on 1, 2 and 3 threads, none stored when one in any range "
          "does not fit",
          "[pairs][threads]") {
  const Box box{10.0, 10.0, true};
  const int n = 1000;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> coordinate(-30, 30);
  Eigen::Array2Xd x = Eigen::Array2Xd::NullaryExpr(2, n, [&] { return coordinate(rng); });
  std::vector<Pair> list;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j <= i + 3 && j < n; ++j)
      list.push_back({i, j});
  const PairList pairs = list;
  for (const int threads : {1, 2, 3}) {
    DYNAMIC_SECTION(threads << " threads") {
      use_threads({threads, "test"});
      REQUIRE(runs_threaded(static_cast<long>(pairs.size())) == (threads > 1));
      PairIndex index;
      build_pair_index(pairs, x, box, true, index);
      REQUIRE(index.has_images(box));
      check_stored_images(pairs, x, box, index);
      Eigen::Array2Xd far = x;
      far(0, n - 1) += 40000 * box.lx; // in the last pair, (n - 2, n - 1)
      build_pair_index(pairs, far, box, true, index);
      CHECK_FALSE(index.has_images(box));
      use_threads({1, "test"});
    }
  }
}

// A state whose pairs were replaced (same count, other pairs) while its index stayed: on two
// threads the forces must equal the one-thread sum over the new pairs, bit for bit.
TEST_CASE("pair index: replaced pairs are never summed with a stale index", "[pairs][threads]") {
  Simulation sim = build_simulation(parse_scene(kKickedPacking, {}));
  for (int s = 0; s < 200; ++s)
    sim.stepper->step(sim.state, *sim.model);
  const Model& model = *sim.model;
  State replaced = sim.state; // pairs and index copied together: index current
  REQUIRE(replaced.pair_index.matches(replaced.size(), replaced.pairs));

  // Drop the first touching pair and list another, not touching, in its sorted place: the same
  // count, so only the list's identity tells the old index from a valid one.
  Forces before;
  use_threads({1, "test"});
  model.evaluate(sim.state, 0.0, before);
  std::vector<Pair> list = sim.state.pairs.list();
  std::vector<double> history = sim.state.history;
  std::size_t touching = 0;
  while (before.history.size() > touching && before.history[touching] == 0 &&
         before.slip_rate[touching] == 0)
    ++touching;
  REQUIRE(touching < list.size());
  const Pair dropped = list[touching];
  list.erase(list.begin() + touching);
  history.erase(history.begin() + touching);
  const Pair added{dropped.i, dropped.i == 0 ? replaced.size() - 1 : 0};
  const Pair lo{std::min(added.i, added.j), std::max(added.i, added.j)};
  auto at = std::lower_bound(list.begin(), list.end(), lo, [](const Pair& a, const Pair& b) {
    return a.i < b.i || (a.i == b.i && a.j < b.j);
  });
  REQUIRE((at == list.end() || at->i != lo.i || at->j != lo.j));
  history.insert(history.begin() + (at - list.begin()), 0.0);
  list.insert(at, lo);
  replaced.pairs = list;
  replaced.history = history;
  REQUIRE(replaced.pairs.size() == sim.state.pairs.size());
  CHECK_FALSE(replaced.pair_index.matches(replaced.size(), replaced.pairs));

  Forces one, two;
  model.evaluate(replaced, 0.0, one);
  use_threads({2, "test"});
  model.evaluate(replaced, 0.0, two);
  use_threads({1, "test"});
  CHECK((one.force == two.force).all());
  CHECK((one.torque == two.torque).all());
  CHECK(one.contacts == before.contacts - 1);
  // The dropped contact's force is missing on its disks: the pair list was really used.
  CHECK((one.force.col(dropped.j) != before.force.col(dropped.j)).any());
}

// Reference: the definition of owned_ranges (src/core/pair_index.hpp), by brute force: two
// species blocks (radii 0.5 for disks 0 to 499, 0.7 above), and in each block the boundaries are
// whole kDiskBlock blocks from its start covering it, and each thread's segment holds its share
// of the block's pair entries to within one disk block's entries (no split at that granularity
// can do better). The list is uneven on purpose, as the large disks make it: those of the second
// block have four times the pairs, so segments of equal disk counts fail the balance check, and
// a single range over both blocks fails the per-block check.
TEST_CASE("owned ranges: per species block, block boundaries, balanced by pair entries",
          "[pairs][threads]") {
  const int n = 1024, m = 500;
  std::vector<Pair> list;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j <= std::min(n - 1, i + (i >= m ? 8 : 2)); ++j)
      list.push_back({i, j});
  const PairList pairs(list);
  PairIndex index;
  build_pair_index(pairs, Eigen::Array2Xd::Zero(2, n), Box{1e3, 1e3, false}, false, index);
  Eigen::ArrayXd radius = Eigen::ArrayXd::Constant(n, 0.7);
  radius.head(m) = 0.5;
  const auto entries = [&](int a, int b) {
    return std::int64_t(index.row_start[b] - index.row_start[a]) + index.column_start[b] -
           index.column_start[a];
  };
  for (int threads = 1; threads <= 4; ++threads) {
    CAPTURE(threads);
    OwnedRanges r;
    owned_ranges(index, radius, threads, r);
    REQUIRE(r.block_start == std::vector<int>{0, m, n});
    for (int b = 0; b < 2; ++b) {
      CAPTURE(b);
      const int m0 = r.block_start[b], m1 = r.block_start[b + 1];
      std::int64_t block_max = 0;
      for (int q = m0; q < m1; q += kDiskBlock)
        block_max = std::max(block_max, entries(q, std::min(m1, q + kDiskBlock)));
      CHECK(r.start(b, 0) == m0);
      CHECK(r.start(b, threads) == m1);
      for (int t = 0; t < threads; ++t) {
        CAPTURE(t);
        CHECK(r.start(b, t) <= r.start(b, t + 1));
        CHECK((r.start(b, t) - m0) % kDiskBlock == 0);
        const double share = double(entries(m0, m1)) / threads;
        CHECK(std::abs(entries(r.start(b, t), r.start(b, t + 1)) - share) <= block_max);
      }
    }
  }
}

// Reference: the definition of the incoming lists (src/core/pair_index.hpp, IncomingPairs), by a
// scan of the whole list: for thread t and block s, the pairs (i, d) with d one of t's disks and
// i among the disks between t's segment in block s - 1 (or 0) and its segment in block s, in
// increasing pair order. The list joins disks across blocks and segments (j up to 300 past i).
TEST_CASE("incoming pairs: each thread's pairs from the other threads' disks, by gap, in order",
          "[pairs][threads]") {
  const int n = 1024, m = 500;
  std::vector<Pair> list;
  std::mt19937 rng(7);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < std::min(n, i + 300); ++j)
      if (rng() % 40 == 0) list.push_back({i, j});
  const PairList pairs(list);
  PairIndex index;
  build_pair_index(pairs, Eigen::Array2Xd::Zero(2, n), Box{1e3, 1e3, false}, false, index);
  Eigen::ArrayXd radius = Eigen::ArrayXd::Constant(n, 0.7);
  radius.head(m) = 0.5;
  for (int threads = 2; threads <= 4; ++threads) {
    CAPTURE(threads);
    OwnedRanges r;
    owned_ranges(index, radius, threads, r);
    const int blocks = static_cast<int>(r.block_start.size()) - 1;
    REQUIRE(blocks == 2);
    r.incoming.ids.resize(threads);
    r.incoming.starts.resize(threads);
    for (int t = 0; t < threads; ++t) {
      CAPTURE(t);
      build_incoming(r, index, pairs.data(), t, r.incoming);
      const auto mine = [&](int d) {
        for (int b = 0; b < blocks; ++b)
          if (r.start(b, t) <= d && d < r.start(b, t + 1)) return true;
        return false;
      };
      int from = 0;
      REQUIRE(r.incoming.starts[t].size() == std::size_t(blocks + 1));
      for (int s = 0; s < blocks; ++s) {
        CAPTURE(s);
        std::vector<std::int32_t> expected;
        for (std::size_t k = 0; k < pairs.size(); ++k)
          if (pairs[k].i >= from && pairs[k].i < r.start(s, t) && mine(pairs[k].j))
            expected.push_back(static_cast<std::int32_t>(k));
        const std::vector<std::int32_t> got(r.incoming.ids[t].begin() + r.incoming.starts[t][s],
                                            r.incoming.ids[t].begin() +
                                                r.incoming.starts[t][s + 1]);
        CHECK(got == expected);
        if (s > 0 || t > 0) CHECK_FALSE(expected.empty()); // not a vacuous case
        from = r.start(s, t + 1);
      }
    }
  }
}

// Reference: the radii themselves. With at most kMaxSpeciesBlocks runs of equal radius, each
// disk's radius from its index (BlockRadii::of) is its radius, exactly, at every disk including
// each block's first and last; with more runs the ranges say so (the pair loop then gathers).
TEST_CASE("owned ranges: the radius of every disk from its species block, when the radii form "
          "at most kMaxSpeciesBlocks runs",
          "[pairs]") {
  const int n = 700;
  const std::vector<Pair> list{{0, 1}, {1, 2}};
  const PairList pairs(list);
  PairIndex index;
  build_pair_index(pairs, Eigen::Array2Xd::Zero(2, n), Box{1e3, 1e3, false}, false, index);
  for (const int runs : {1, 2, 4, 5}) {
    CAPTURE(runs);
    Eigen::ArrayXd radius(n);
    for (int d = 0; d < n; ++d)
      radius[d] = 0.5 + 0.1 * (d * runs / n);
    OwnedRanges r;
    owned_ranges(index, radius, 1, r);
    REQUIRE(r.radius_by_block == (runs <= kMaxSpeciesBlocks));
    if (!r.radius_by_block) continue;
    CHECK(r.block_start.size() == std::size_t(runs + 1));
    int wrong = 0;
    for (int d = 0; d < n; ++d)
      wrong += r.block_radii.of(d) != radius[d];
    CHECK(wrong == 0);
  }
}

// Reference: the one-thread evaluation (every pair in list order on one thread, no ranges), exact:
// on 2 and 3 threads each disk receives the same terms in the same order (README "Threads").
TEST_CASE("pair loop: forces, torques, histories and sums bit for bit on 1, 2 and 3 threads",
          "[pairs][threads]") {
  Simulation sim = build_simulation(parse_scene(kKickedPacking, {}));
  for (int s = 0; s < 200; ++s)
    sim.stepper->step(sim.state, *sim.model);
  REQUIRE(sim.state.pairs.size() >= std::size_t(kParallelMin)); // the threaded path runs
  Forces one;
  use_threads({1, "test"});
  sim.model->evaluate(sim.state, 1e-3, one);
  for (int threads : {2, 3}) {
    CAPTURE(threads);
    Forces many;
    use_threads({threads, "test"});
    sim.model->evaluate(sim.state, 1e-3, many);
    use_threads({1, "test"});
    CHECK((one.force == many.force).all());
    CHECK((one.torque == many.torque).all());
    CHECK(one.history == many.history);
    CHECK(one.slip_rate == many.slip_rate);
    CHECK(one.virial == many.virial);
    CHECK(one.contacts == many.contacts);
    CHECK(one.max_overlap == many.max_overlap);
  }
}
