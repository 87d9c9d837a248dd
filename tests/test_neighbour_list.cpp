// The Verlet list (models/neighbour_list.hpp) against brute force.
//
// Reference everywhere: the O(N^2) search over all pairs i < j for centre distance
// < R_i + R_j + skin (minimum image when periodic), sorted by (i, j). Exact equality of the
// pair sets (both use the same separation and the same strict inequality).
#include "models/neighbour_list.hpp"
#include "src/core/errors.hpp"
#include "src/core/pair_index.hpp"
#include "src/core/threads.hpp"
#include "src/run/run_scene.hpp"
#include "src/scene/scene.hpp"
#include "tests/problems/steppers.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <utility>
#include <vector>

using namespace granudiff;

namespace {

using PairList = std::vector<std::pair<int, int>>;
bool less(const Pair& a, const Pair& b) {
  return a.i < b.i || (a.i == b.i && a.j < b.j);
}

// Pairs as (i, j) values, for comparisons.
PairList plain(const std::vector<Pair>& pairs) {
  PairList out;
  for (const Pair& p : pairs)
    out.emplace_back(p.i, p.j);
  return out;
}

std::vector<Pair> brute(const Box& box, const Eigen::ArrayXd& radius, const Eigen::Array2Xd& x,
                        double skin) {
  std::vector<Pair> out;
  const int n = static_cast<int>(x.cols());
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      double dx = x(0, i) - x(0, j), dy = x(1, i) - x(1, j);
      if (box.periodic) minimum_image<true>(box, dx, dy);
      const double cut = radius[i] + radius[j] + skin;
      if (dx * dx + dy * dy < cut * cut) out.push_back({i, j});
    }
  return out;
}
PairList brute_pairs(const Box& box, const Eigen::ArrayXd& radius, const Eigen::Array2Xd& x,
                     double skin) {
  return plain(brute(box, radius, x, skin));
}

bool sorted_unique(const std::vector<Pair>& pairs) {
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    if (pairs[k].i >= pairs[k].j) return false;
    if (k > 0 && !less(pairs[k - 1], pairs[k])) return false;
  }
  return true;
}

// Binary radii as in Particles::binary: first half small.
Eigen::ArrayXd binary_radii(int n) {
  Eigen::ArrayXd r(n);
  for (int i = 0; i < n; ++i)
    r[i] = i < n / 2 ? 0.5 : 0.7;
  return r;
}

// n disks uniform in [lo, hi)^2 per axis (unwrapped positions may lie outside a periodic box:
// each is shifted by a random number of box lengths, which the list must fold).
Eigen::Array2Xd random_positions(int n, double lo_x, double hi_x, double lo_y, double hi_y,
                                 std::mt19937_64& rng) {
  std::uniform_real_distribution<double> ux(lo_x, hi_x), uy(lo_y, hi_y);
  Eigen::Array2Xd x(2, n);
  for (int i = 0; i < n; ++i)
    x(0, i) = ux(rng), x(1, i) = uy(rng);
  return x;
}

struct Config {
  const char* name;
  Box box;
  int n;
};

} // namespace

// A rebuild writes its list into the buffer of the list it replaced, each thread's part sized
// by the previous list's pairs of its disks (models/neighbour_list.cpp): a denser state (the
// same disks squeezed to 60% of the box, over twice the pairs) outgrows every part's room, a
// sparser one leaves room over, and a rebuild at the same positions fits exactly. Reference:
// brute force, exact equality, on 1, 2 and 3 threads, with the histories carried over (each
// pair kept keeps its value, a new pair has 0).
TEST_CASE("neighbour list: rebuilds into the replaced list's buffers equal the brute-force search "
          "when the list grows, shrinks or stays",
          "[neighbours][threads]") {
  const double skin = 0.3;
  const int threads = GENERATE(1, 2, 3);
  CAPTURE(threads);
  use_threads({threads, "test"});
  std::mt19937_64 rng(777);
  const int n = 2000;
  const Box box{60, 60, false};
  const Eigen::ArrayXd r = binary_radii(n);
  State s;
  s.position = random_positions(n, 0, box.lx, 0, box.ly, rng);
  const Eigen::Array2Xd loose = s.position;
  NeighbourList list(box, r, skin);
  list.rebuild(s, r, true);
  for (std::size_t k = 0; k < s.history.size(); ++k)
    s.history[k] = 1.0 + static_cast<double>(s.pairs[k].i) + 1e-4 * s.pairs[k].j;
  std::vector<std::size_t> sizes{s.pairs.size()};
  for (const double squeeze : {0.6, 0.6, 1.0}) {
    CAPTURE(squeeze);
    const std::vector<Pair> old = s.pairs;
    const std::vector<double> old_history = s.history;
    s.position = loose * squeeze;
    list.rebuild(s, r, true);
    CHECK(plain(s.pairs) == brute_pairs(box, r, s.position, skin));
    REQUIRE(s.history.size() == s.pairs.size());
    std::size_t o = 0, wrong = 0;
    for (std::size_t k = 0; k < s.pairs.size(); ++k) {
      const Pair p = s.pairs[k];
      while (o < old.size() && (old[o].i < p.i || (old[o].i == p.i && old[o].j < p.j)))
        ++o;
      const bool kept = o < old.size() && old[o].i == p.i && old[o].j == p.j;
      wrong += s.history[k] != (kept ? old_history[o] : 0.0);
    }
    CHECK(wrong == 0);
    sizes.push_back(s.pairs.size());
  }
  CAPTURE(sizes);
  CHECK(sizes[1] > 2 * sizes[0]); // outgrew its room
  CHECK(sizes[2] == sizes[1]);
  CHECK(sizes[3] == sizes[0]);
  use_threads({1, "test"});
}

// Periodic boxes from 2 cells wide (side 3.5 < 3 * (2 R_large + skin) = 5.1, still above the
// scene's minimum-image limit 3.4) to many cells, and open scenes, including a sparse one whose
// cell grid is coarsened. Reference: brute force, exact equality.
// On 1, 2 and 3 threads: the 2000-disk search runs in one range of disks per thread, whose lists
// are joined.
TEST_CASE("neighbour list: pairs equal the brute-force O(N^2) search (periodic and open, 1, 2 "
          "and 3 threads)",
          "[neighbours][threads]") {
  const double skin = 0.3;
  const int threads = GENERATE(1, 2, 3);
  use_threads({threads, "test"});
  const std::vector<Config> configs = {
      {"periodic 3.5 x 3.5 (2 x 2 cells)", {3.5, 3.5, true}, 8},
      {"periodic 3.5 x 30 (2 x 17 cells)", {3.5, 30, true}, 60},
      {"periodic 5.2 x 5.2 (3 x 3 cells)", {5.2, 5.2, true}, 20},
      {"periodic 6.9 x 6.0 (4 x 3 cells)", {6.9, 6.0, true}, 30},
      {"periodic 20 x 13 (11 x 7 cells)", {20, 13, true}, 200},
      {"periodic 60 x 60", {60, 60, true}, 2000},
      {"open 10 x 10", {10, 10, false}, 100},
      {"open 40 x 4", {40, 4, false}, 150},
      {"open 3 x 3 (one cell)", {3, 3, false}, 10},
  };
  std::mt19937_64 rng(12345);
  for (const Config& c : configs)
    for (int trial = 0; trial < 5; ++trial) {
      DYNAMIC_SECTION(c.name << ", trial " << trial) {
        const Eigen::ArrayXd r = binary_radii(c.n);
        State s;
        s.position = random_positions(c.n, 0, c.box.lx, 0, c.box.ly, rng);
        if (c.box.periodic && trial % 2 == 1) { // unwrapped positions, up to 3 boxes away
          std::uniform_int_distribution<int> shift(-3, 3);
          for (int i = 0; i < c.n; ++i)
            s.position(0, i) += shift(rng) * c.box.lx, s.position(1, i) += shift(rng) * c.box.ly;
        }
        NeighbourList list(c.box, r, skin);
        list.rebuild(s, r, false);
        const auto expected = brute_pairs(c.box, r, s.position, skin);
        CAPTURE(s.pairs.size(), expected.size());
        CHECK(sorted_unique(s.pairs));
        CHECK(plain(s.pairs) == expected);
        CHECK(!expected.empty());
      }
    }

  SECTION("open and sparse: a cluster plus far outliers (coarsened grid)") {
    const int n = 300;
    const Box box{1e4, 1e4, false};
    const Eigen::ArrayXd r = binary_radii(n);
    State s;
    s.position = random_positions(n, 0, 15, 0, 15, rng);
    for (int i = 0; i < n; i += 37)
      s.position(0, i) = 5000 + i, s.position(1, i) = -3000 + 2 * i;
    NeighbourList list(box, r, skin);
    list.rebuild(s, r, false);
    const auto expected = brute_pairs(box, r, s.position, skin);
    CHECK(sorted_unique(s.pairs));
    CHECK(plain(s.pairs) == expected);
  }

  SECTION("skin larger than the disks, and a pair across both periodic boundaries") {
    const Box box{12, 12, true};
    const Eigen::ArrayXd r = binary_radii(4);
    State s;
    s.position.resize(2, 4);
    s.position << 0.1, 11.9, 6.0, 30.05, // disk 3 sits at (6.05, 6.05) once folded
        0.1, 11.9, 6.0, -17.95;
    NeighbourList list(box, r, 2.0);
    list.rebuild(s, r, false);
    const auto expected = brute_pairs(box, r, s.position, 2.0);
    CHECK(plain(s.pairs) == expected);
    CHECK(expected.size() == 2); // (0, 1) through the corner, (2, 3) through the unwrap
  }
  use_threads({1, "test"});
}

// Reference: each surviving pair keeps its history value, a new pair gets 0, a vanished pair is
// gone (history array parallel to pairs); refresh() rebuilds exactly when some disk moved more
// than skin / 2 since the last build.
// The histories' merge runs over ranges of the new list, one per thread: 1, 2 and 3 threads, on a
// list long enough for the threaded path.
TEST_CASE("neighbour list: histories survive rebuilds (on 1, 2 and 3 threads) and refresh only "
          "past skin / 2",
          "[neighbours][threads]") {
  const double skin = 0.3;
  for (const bool periodic : {true, false})
    for (const int threads : {1, 2, 3}) {
      DYNAMIC_SECTION((periodic ? "periodic" : "open") << ", " << threads << " threads") {
        use_threads({threads, "test"});
        const Box box{18, 18, periodic}; // 200 disks: over kParallelMin pairs, open too
        const int n = 200;
        const Eigen::ArrayXd r = binary_radii(n);
        std::mt19937_64 rng(periodic ? 7 : 8);
        State s;
        s.position = random_positions(n, 0, box.lx, 0, box.ly, rng);
        NeighbourList list(box, r, skin);
        list.rebuild(s, r, true);
        REQUIRE(s.history.size() == s.pairs.size());
        REQUIRE(runs_threaded(static_cast<long>(s.pairs.size())) == (threads > 1));
        CHECK(std::all_of(s.history.begin(), s.history.end(), [](double h) { return h == 0; }));

        auto value = [](const Pair& p) { return 1000.0 * p.i + p.j + 0.25; };
        for (int round = 0; round < 4; ++round) {
          std::map<std::pair<int, int>, double> before;
          for (std::size_t k = 0; k < s.pairs.size(); ++k) {
            s.history[k] = value(s.pairs[k]);
            before[{s.pairs[k].i, s.pairs[k].j}] = s.history[k];
          }
          // Move every disk by up to 0.4 per axis (some across the boundary).
          std::uniform_real_distribution<double> jiggle(-0.4, 0.4);
          for (int i = 0; i < n; ++i)
            s.position(0, i) += jiggle(rng), s.position(1, i) += jiggle(rng);
          list.rebuild(s, r, true);
          REQUIRE(plain(s.pairs) == brute_pairs(box, r, s.position, skin));
          REQUIRE(s.history.size() == s.pairs.size());
          int kept = 0, fresh = 0;
          for (std::size_t k = 0; k < s.pairs.size(); ++k) {
            const auto it = before.find({s.pairs[k].i, s.pairs[k].j});
            if (it != before.end()) {
              CHECK(s.history[k] == it->second);
              ++kept;
            } else {
              CHECK(s.history[k] == 0.0);
              ++fresh;
            }
          }
          CAPTURE(kept, fresh, before.size());
          CHECK(kept > 0);
          CHECK(fresh > 0);
          CHECK(kept < static_cast<int>(before.size())); // some pairs vanished
        }

        // keep_history = false leaves the history array alone.
        const std::vector<double> untouched = s.history;
        s.position(0, 0) += 1.0;
        list.rebuild(s, r, false);
        CHECK(s.history == untouched);

        // refresh(): no rebuild while every disk moved at most skin / 2 from the last build.
        s.history.assign(s.pairs.size(), 0.0);
        const long builds = list.builds();
        s.position(1, 5) += 0.149;
        s.position(0, 9) -= 0.1;
        CHECK_FALSE(list.refresh(s, r, true));
        CHECK(list.builds() == builds);
        s.position(1, 5) += 0.002; // now 0.151 > skin / 2
        CHECK(list.refresh(s, r, true));
        CHECK(list.builds() == builds + 1);
        CHECK(plain(s.pairs) == brute_pairs(box, r, s.position, skin));
        use_threads({1, "test"});
      }
    }
}

// Reference: the rule itself, disk by disk. The displacement check runs over the pair loop's
// disk segments per thread (owned_ranges); it must see every disk, the first and the last of
// each segment included: each disk in turn moved by 0.149 (< skin / 2) keeps the list, by 0.151
// rebuilds it, on 1, 2 and 3 threads (600 disks: the threaded path runs).
TEST_CASE("neighbour list: the displacement check sees every disk on 1, 2 and 3 threads",
          "[neighbours][threads]") {
  const double skin = 0.3;
  const Box box{30, 30, true};
  const int n = 600;
  const Eigen::ArrayXd r = binary_radii(n);
  std::mt19937_64 rng(11);
  State s;
  s.position = random_positions(n, 0, box.lx, 0, box.ly, rng);
  NeighbourList list(box, r, skin);
  for (const int threads : {1, 2, 3}) {
    CAPTURE(threads);
    use_threads({threads, "test"});
    int missed = 0, early = 0;
    for (int d = 0; d < n; ++d) {
      list.rebuild(s, r, false);
      build_pair_index(s.pairs, s.position, box, false, s.pair_index);
      OwnedRanges owners;
      owned_ranges(s.pair_index, r, threads, owners);
      s.position(1, d) += 0.149;
      early += list.refresh(s, r, false, owners);
      s.position(1, d) += 0.002;
      missed += !list.refresh(s, r, false, owners);
    }
    use_threads({1, "test"});
    CHECK(early == 0);
    CHECK(missed == 0);
  }
}

namespace {

// 200 disks (100 small, 100 large) on a 20 x 10 checkerboard of spacing a, so that neighbours
// are small-large (a > 1.2) and diagonal neighbours like (a sqrt 2 > 1.4): area fraction 0.6.
Scene dense_scene(const std::string& stepper, bool frictional) {
  const int nx = 20, ny = 10, n = nx * ny;
  const double disk_area = M_PI * (100 * 0.25 + 100 * 0.49);
  const double a = std::sqrt(disk_area / 0.6 / n);
  std::vector<std::array<double, 2>> pos(n);
  int small = 0, large = n / 2;
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix) {
      const int k = (ix + iy) % 2 == 0 ? small++ : large++;
      pos[k] = {(ix + 0.5) * a, (iy + 0.5) * a};
    }
  std::ostringstream t;
  t.precision(17);
  t << "[system]\nn = " << n << "\nbox = [" << nx * a << ", " << ny * a << "]\nperiodic = true\n"
    << "[contact]\nmu = " << (frictional ? 0.3 : 0.0) << "\n"
    << "[agitation]\ngamma = 1.0\nGamma = 40.0\n" // free-disk T = Gamma / (4 gamma) = 10
    << "[initial]\nposition = [";
  for (int k = 0; k < n; ++k)
    t << (k ? ", " : "") << "[" << pos[k][0] << ", " << pos[k][1] << "]";
  // Hot start (each component of rms 3.5) so that the lattice melts at once.
  std::mt19937_64 rng(3);
  std::normal_distribution<double> gauss(0.0, 3.5);
  t << "]\nvelocity = [";
  for (int k = 0; k < n; ++k) {
    const double vx = gauss(rng), vy = gauss(rng);
    t << (k ? ", " : "") << "[" << vx << ", " << vy << "]";
  }
  t << "]\n[integrator]\nstepper = \"" << stepper << "\"\ndt = 5e-4\n[run]\nsteps = 0\nseed = 4\n";
  return parse_scene(t.str(), {}, "dense neighbour-list test");
}

} // namespace

// Reference: at every step the set of touching pairs found by brute force over all 19900 pairs
// (minimum image) is contained in the Verlet list, and the model's forces, torques, virial and
// contact count equal those of an evaluation over all pairs (same history for listed pairs, 0
// otherwise) to 1e-12 relative: no contact is missed between rebuilds. After every rebuild the
// list equals the brute-force list exactly. The run is checked to rebuild many times and to
// carry disks across the periodic boundary.
TEST_CASE("neighbour list: agitated dense run (phi = 0.6) never misses a contact",
          "[neighbours][dynamics]") {
  for (const auto& stepper : granudiff::test::steppers_under_test())
    for (const bool frictional : {true, false}) {
      DYNAMIC_SECTION(stepper << (frictional ? ", frictional" : ", frictionless")) {
        const Scene scene = dense_scene(stepper, frictional);
        Simulation sim = build_simulation(scene);
        const Box box = sim.model->box();
        const Eigen::ArrayXd& r = sim.model->particles().radius;
        const int n = sim.state.size();
        const Eigen::Array2Xd start = sim.state.position;

        State all; // the same state listing every pair
        for (int i = 0; i < n; ++i)
          for (int j = i + 1; j < n; ++j)
            all.pairs.push_back({i, j});

        long last_builds = sim.model->neighbour_builds(), rebuild_checks = 0;
        long missed = 0, max_contacts = 0, min_contacts = n;
        double worst = 0;
        Forces listed, full;
        const int steps = 2000;
        for (int step = 1; step <= steps; ++step) {
          sim.stepper->step(sim.state, *sim.model);
          const State& s = sim.state;
          if (sim.model->neighbour_builds() != last_builds) {
            last_builds = sim.model->neighbour_builds();
            CHECK(plain(s.pairs) == brute_pairs(box, r, s.position, scene.skin));
            ++rebuild_checks;
          }
          // Touching pairs by brute force must be listed.
          const auto touching = brute(box, r, s.position, 0.0);
          for (const Pair& p : touching)
            missed += !std::binary_search(s.pairs.begin(), s.pairs.end(), p, less);
          if (step % 10 != 0) continue;
          all.position = s.position;
          all.velocity = s.velocity;
          all.omega = s.omega;
          all.history.clear();
          if (sim.model->has_history()) {
            REQUIRE(s.history.size() == s.pairs.size());
            all.history.assign(all.pairs.size(), 0.0);
            for (std::size_t k = 0; k < s.pairs.size(); ++k) {
              const Pair& p = s.pairs[k];
              // index of (i, j) in the all-pairs list
              const std::size_t idx =
                  static_cast<std::size_t>(p.i) * (2 * n - p.i - 1) / 2 + (p.j - p.i - 1);
              all.history[idx] = s.history[k];
            }
          } else {
            CHECK(s.history.empty());
          }
          sim.model->evaluate(s, 0.0, listed);
          sim.model->evaluate(all, 0.0, full);
          CHECK(listed.contacts == full.contacts);
          CHECK(listed.contacts == static_cast<int>(touching.size()));
          const double scale = std::max(1.0, full.force.abs().maxCoeff());
          worst = std::max(worst, (listed.force - full.force).abs().maxCoeff() / scale);
          worst = std::max(worst, (listed.torque - full.torque).abs().maxCoeff() / scale);
          worst = std::max(worst, std::abs(listed.virial - full.virial) / scale);
          max_contacts = std::max<long>(max_contacts, full.contacts);
          if (step > 200) min_contacts = std::min<long>(min_contacts, full.contacts);
        }
        // Disks that ended in another periodic image than they started in.
        int crossed = 0;
        for (int i = 0; i < n; ++i)
          crossed +=
              std::floor(sim.state.position(0, i) / box.lx) != std::floor(start(0, i) / box.lx) ||
              std::floor(sim.state.position(1, i) / box.ly) != std::floor(start(1, i) / box.ly);
        CAPTURE(sim.model->neighbour_builds(), rebuild_checks, crossed, worst, min_contacts,
                max_contacts);
        CHECK(missed == 0);
        CHECK(worst < 1e-12);
        CHECK(sim.model->neighbour_builds() > 20);
        CHECK(crossed > 5);
        CHECK(min_contacts > 5); // dense: contacts throughout
      }
    }
}

// A blow-up between two stability checks reaches the list rebuild with non-finite positions;
// a cell index from NaN is undefined behaviour (it crashed the mu = 10 packing at dt = 0.03,
// studies/stability). Reference: the run layer's contract, exit 3 = UnstableRun.
TEST_CASE("neighbour list: a rebuild with non-finite positions is an UnstableRun, not a crash",
          "[neighbours]") {
  for (const bool periodic : {true, false}) {
    DYNAMIC_SECTION((periodic ? "periodic" : "open")) {
      const Box box{14, 14, periodic};
      const int n = 40;
      std::mt19937_64 rng(11);
      State s;
      s.position = random_positions(n, 0, box.lx, 0, box.ly, rng);
      const Eigen::ArrayXd r = binary_radii(n);
      NeighbourList list(box, r, 0.3);
      list.rebuild(s, r, true);
      // A disk thrown to infinity has moved past skin / 2: refresh rebuilds, and must refuse.
      s.position(0, 7) = std::numeric_limits<double>::infinity();
      CHECK_THROWS_AS(list.refresh(s, r, true), UnstableRun);
      // NaN compares false (refresh's max ignores it); a forced rebuild must still refuse.
      s.position(0, 7) = std::numeric_limits<double>::quiet_NaN();
      CHECK_THROWS_AS(list.rebuild(s, r, true), UnstableRun);
    }
  }
}
