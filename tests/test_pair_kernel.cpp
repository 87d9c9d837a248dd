// The staged, vectorised pair loop (models/disk_model.hpp, chunk_terms) against an independent
// reference: a brute-force O(N^2) loop over every pair i < j, pair by pair in scalar code, with
// the minimum image by division (not the stored image shifts), the contact law built here from
// the scene's constants (not by make_model), the stored history looked up by (i, j) (0 for a
// pair the list does not hold), and the
// terms summed per disk in pair order, so it shares with the kernel only the one-pair
// expressions (pair_geometry, set_normal_rate, set_slip, the law's evaluate). Above the pair
// loop's prefetch threshold (1e5 disks) O(N^2) is too slow: there the same scalar loop runs
// over the listed pairs, and shares the list with the kernel too.
//
// Tolerance: the same expressions may be contracted into fused multiply-adds differently in
// vector and scalar code (a few ulps per term), so a disk's force and torque may differ from
// the reference by 8 eps times the sum of the magnitudes of its pair terms (each term a few ulps
// off, summed over the disk's contacts); the per-pair history and slip rate by 8 eps of their
// inputs' magnitudes (|s| + h |v_t|, |v_t|); contact count exact, virial 1e-13 relative.
#include "models/contact_law.hpp"
#include "models/damping_linear.hpp"
#include "models/disk_model.hpp"
#include "models/normal_hertz.hpp"
#include "models/tangential_mindlin.hpp"
#include "src/core/threads.hpp"
#include "src/protocols/tile.hpp"
#include "src/run/run_scene.hpp"
#include "tests/packing_forces.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

using namespace granudiff;
using namespace granudiff::testing;

namespace {

using Law = ContactLaw<HertzNormal, LinearDamping, MindlinCoulomb>;

struct Reference {
  Eigen::Array2Xd force, force_scale; // per disk: the sum of the terms and of their magnitudes
  Eigen::ArrayXd torque, torque_scale;
  std::map<std::pair<int, int>, std::pair<double, double>> history; // (i, j): history, slip rate
  std::map<std::pair<int, int>, double> history_scale;
  double virial = 0;
  int contacts = 0;
};

// Candidates: every pair i < j in order (O(N^2)), or, for a state too large for that, the
// listed pairs, in list order, which is the same (i, j) order: the sums are the same as long as
// the list holds every touching pair (the neighbour list's tests).
enum class Candidates { all, listed };

Reference brute_force(const State& s, const Particles& p, const Box& box, const Law& law, double h,
                      Candidates candidates = Candidates::all) {
  const int n = s.size();
  std::map<std::pair<int, int>, double> stored;
  for (std::size_t k = 0; k < s.pairs.size(); ++k)
    stored[{s.pairs[k].i, s.pairs[k].j}] = s.history[k];
  Reference r;
  r.force = r.force_scale = Eigen::Array2Xd::Zero(2, n);
  r.torque = r.torque_scale = Eigen::ArrayXd::Zero(n);
  std::vector<std::pair<int, int>> pairs;
  if (candidates == Candidates::all)
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j)
        pairs.emplace_back(i, j);
  else
    for (const Pair& q : s.pairs)
      pairs.emplace_back(q.i, q.j);
  for (const auto& [i, j] : pairs) {
    double dx = s.position(0, i) - s.position(0, j), dy = s.position(1, i) - s.position(1, j);
    if (box.periodic) {
      dx -= box.lx * std::nearbyint(dx / box.lx);
      dy -= box.ly * std::nearbyint(dy / box.ly);
    }
    const double reach = p.radius[i] + p.radius[j];
    if (dx * dx + dy * dy >= reach * reach) continue;
    ContactGeometry g = pair_geometry(dx, dy, dx * dx + dy * dy, reach);
    g.sqrt_delta = std::sqrt(g.delta);
    const double dvx = s.velocity(0, i) - s.velocity(0, j);
    const double dvy = s.velocity(1, i) - s.velocity(1, j);
    set_normal_rate(g, dvx, dvy);
    set_slip(g, p.radius[i], p.radius[j], dvx, dvy, s.omega[i], s.omega[j]);
    const auto it = stored.find({i, j});
    const double s0 = it == stored.end() ? 0.0 : it->second;
    const PairForce f = law.evaluate(g, s0 + h * g.vt);
    const double fx = f.fn * g.nx - f.ft * g.ny, fy = f.fn * g.ny + f.ft * g.nx;
    r.force(0, i) += fx, r.force(1, i) += fy, r.force(0, j) -= fx, r.force(1, j) -= fy;
    r.force_scale.col(i) += std::abs(fx) + std::abs(fy);
    r.force_scale.col(j) += std::abs(fx) + std::abs(fy);
    r.torque[i] += -g.li * f.ft, r.torque[j] += -g.lj * f.ft;
    r.torque_scale[i] += std::abs(g.li * f.ft), r.torque_scale[j] += std::abs(g.lj * f.ft);
    r.history[{i, j}] = {f.history, g.vt};
    r.history_scale[{i, j}] = std::abs(s0) + h * std::abs(g.vt);
    r.virial += g.r * f.fn;
    ++r.contacts;
  }
  return r;
}

// Each evaluation with want_history true and false: false is honoured at h = 0 only (the stage
// evaluation with rates alone, whose out.history must stay empty while the rest equals the
// reference as with histories); at h > 0 the histories are written all the same.
void check_against_reference(const Simulation& sim, const Law& law, double h,
                             Candidates candidates = Candidates::all) {
  const Reference ref =
      brute_force(sim.state, sim.model->particles(), sim.model->box(), law, h, candidates);
  REQUIRE(ref.contacts >= 500); // many chunks of the kernel hold touching pairs
  constexpr double eps = std::numeric_limits<double>::epsilon();
  for (const bool want_history : {true, false})
    for (int threads : {1, 2, 3}) {
      CAPTURE(want_history, threads);
      Forces out;
      out.want_history = want_history;
      use_threads({threads, "test"});
      sim.model->evaluate(sim.state, h, out);
      use_threads({1, "test"});
      // Slip rates are written for h = 0 only (models/model.hpp).
      const bool rates = h == 0;
      REQUIRE(out.slip_rate.size() == (rates ? sim.state.pairs.size() : 0));
      const bool histories = want_history || !rates;
      REQUIRE(out.history.size() == (histories ? sim.state.pairs.size() : 0));
      int bad_force = 0, bad_torque = 0, bad_history = 0, bad_zero = 0;
      for (int d = 0; d < sim.state.size(); ++d) {
        for (int a = 0; a < 2; ++a)
          if (std::abs(out.force(a, d) - ref.force(a, d)) > 8 * eps * ref.force_scale(a, d)) {
            if (bad_force++ == 0)
              UNSCOPED_INFO("disk " << d << " force " << out.force(a, d) << " reference "
                                    << ref.force(a, d));
          }
        if (std::abs(out.torque[d] - ref.torque[d]) > 8 * eps * ref.torque_scale[d]) {
          if (bad_torque++ == 0)
            UNSCOPED_INFO("disk " << d << " torque " << out.torque[d] << " reference "
                                  << ref.torque[d]);
        }
      }
      for (std::size_t k = 0; k < sim.state.pairs.size(); ++k) {
        const std::pair<int, int> key{sim.state.pairs[k].i, sim.state.pairs[k].j};
        const auto it = ref.history.find(key);
        if (it == ref.history.end()) { // not touching: the erased history
          bad_zero += (histories && out.history[k] != 0) || (rates && out.slip_rate[k] != 0);
          continue;
        }
        const double scale = ref.history_scale.at(key);
        if ((histories && std::abs(out.history[k] - it->second.first) > 8 * eps * scale) ||
            (rates && std::abs(out.slip_rate[k] - it->second.second) >
                          8 * eps * std::abs(it->second.second)))
          ++bad_history;
      }
      CHECK(bad_force == 0);
      CHECK(bad_torque == 0);
      CHECK(bad_history == 0);
      CHECK(bad_zero == 0);
      CHECK(out.contacts == ref.contacts);
      CHECK(std::abs(out.virial - ref.virial) <= 1e-13 * std::abs(ref.virial));
    }
}

// The contact law of `scene`, built here from its constants (not by make_model).
Law law_of(const Scene& scene) {
  return Law{{scene.kn}, {scene.gamma_n}, {scene.kt, scene.mu}};
}

// The jammed 64-disk packing of `scene`, copies x copies, moving (damping and slip take part),
// its list built, with stored histories of both signs (some trial histories reach the Coulomb
// cap, some do not).
Simulation tiled_simulation(const Scene& scene, int copies, bool periodic) {
  const PackingRecord base = prepare_packing(packing_params(scene), *scene.phi, {}).record;
  PackingRecord p = tile_packing(base, copies, copies);
  set_motion(p);
  const Scene tiled = jammed_scene(64 * copies * copies, 0.84, 3); // the tiled disks' model
  Simulation sim;
  sim.model = make_model(tiled.model_params(), Box{p.lx, p.ly, periodic}, false);
  sim.state = state_of(p);
  sim.model->refresh_pairs(sim.state);
  for (std::size_t k = 0; k < sim.state.history.size(); ++k)
    sim.state.history[k] = 5e-4 * std::sin(0.9 * k);
  return sim;
}

} // namespace

TEST_CASE("pair kernel: forces, torques, histories (or slip rates alone) and sums of a packing "
          "equal a brute-force scalar O(N^2) evaluation within a few ulps per pair (8 eps of the "
          "terms' magnitudes), periodic and open, on 1, 2 and 3 threads",
          "[pairs][threads]") {
  // 3 x 3 copies: 576 disks, 1000 and more listed pairs (many chunks of the kernel, and the
  // threaded path).
  const Scene scene = jammed_scene(64, 0.84, 3);
  const Law law = law_of(scene);
  for (const bool periodic : {true, false}) {
    CAPTURE(periodic);
    const Simulation sim = tiled_simulation(scene, 3, periodic);
    REQUIRE(sim.state.pairs.size() >= std::size_t(kParallelMin)); // the threaded path runs
    for (const double h : {5e-4, 0.0}) {
      CAPTURE(h);
      check_against_reference(sim, law, h);
    }
  }
}

// The pair loop takes each disk's radius from its species block: a model whose radii form more
// than kMaxSpeciesBlocks runs is refused at construction (one that took them so would compute
// wrong contacts), and one with kMaxSpeciesBlocks runs is built.
TEST_CASE("pair kernel: a disk model whose radii form more than kMaxSpeciesBlocks runs is refused",
          "[pairs]") {
  for (const int runs : {kMaxSpeciesBlocks, kMaxSpeciesBlocks + 1}) {
    CAPTURE(runs);
    Particles p = Particles::binary(100, 0.5, 0.7, 1.0);
    for (int d = 0; d < 100; ++d)
      p.radius[d] = 0.5 + 0.05 * (d * runs / 100);
    const auto build = [&] {
      DiskModel<Law, true> model(p, Box{50, 50, true}, std::nullopt, Law{{2e5}, {5.0}, {2e5, 0.1}},
                                 NeighbourList(Box{50, 50, true}, p.radius, 0.3));
    };
    if (runs > kMaxSpeciesBlocks)
      CHECK_THROWS_AS(build(), std::invalid_argument);
    else
      CHECK_NOTHROW(build());
  }
}

TEST_CASE("pair kernel: at N >= kPrefetchMinDisks (the path with software prefetch) the forces, "
          "torques, histories (or slip rates alone) and sums equal the scalar evaluation of the "
          "listed pairs within a few ulps per pair, on 1, 2 and 3 threads",
          "[pairs][threads]") {
  // 40 x 40 copies: 102400 disks, above the prefetch threshold.
  const Scene scene = jammed_scene(64, 0.84, 3);
  const Law law = law_of(scene);
  const Simulation sim = tiled_simulation(scene, 40, true);
  REQUIRE(sim.state.size() >= kPrefetchMinDisks);
  for (const double h : {5e-4, 0.0}) {
    CAPTURE(h);
    check_against_reference(sim, law, h, Candidates::listed);
  }
}

TEST_CASE(
    "pair kernel: an evaluation given a history step (Forces::history_step: s + scale rate_a, "
    "or s + scale (rate_a + rate_b)) gives the bits of the evaluation of the state whose "
    "histories hold those values, with and without projected histories, on 1, 2 and 3 "
    "threads",
    "[pairs][threads]") {
  // Reference: the same evaluation of a copy of the state with the increment written into its
  // histories first (the pass heun made before), so the two must agree bit for bit.
  const Scene scene = jammed_scene(64, 0.84, 3);
  const Simulation sim = tiled_simulation(scene, 3, true);
  const std::size_t np = sim.state.pairs.size();
  std::vector<double> rate_a(np), rate_b(np);
  for (std::size_t k = 0; k < np; ++k) {
    rate_a[k] = 0.3 * std::cos(1.7 * k);
    rate_b[k] = -0.2 * std::sin(0.4 * k);
  }
  const double h = 5e-4;
  const int terms = GENERATE(1, 2);
  const bool want_history = GENERATE(true, false);
  const int threads = GENERATE(1, 2, 3);
  CAPTURE(terms, want_history, threads);
  const double scale = terms == 1 ? h : 0.5 * h;
  State written = sim.state;
  for (std::size_t k = 0; k < np; ++k)
    written.history[k] = terms == 1 ? sim.state.history[k] + scale * rate_a[k]
                                    : sim.state.history[k] + scale * (rate_a[k] + rate_b[k]);
  Forces stepped, reference;
  stepped.want_history = reference.want_history = want_history;
  stepped.history_step = {rate_a.data(), terms == 2 ? rate_b.data() : nullptr, scale};
  use_threads({threads, "test"});
  sim.model->evaluate(sim.state, 0.0, stepped);
  sim.model->evaluate(written, 0.0, reference);
  use_threads({1, "test"});
  REQUIRE(reference.contacts >= 500);
  CHECK((stepped.force == reference.force).all());
  CHECK((stepped.torque == reference.torque).all());
  CHECK(stepped.history == reference.history);
  CHECK(stepped.slip_rate == reference.slip_rate);
  CHECK(stepped.virial == reference.virial);
  CHECK(stepped.contacts == reference.contacts);
  CHECK(stepped.max_overlap == reference.max_overlap);
  // The increment changes the result (the test would pass on an evaluation that ignored it only
  // if the rates did nothing).
  Forces unstepped;
  sim.model->evaluate(sim.state, 0.0, unstepped);
  CHECK((unstepped.force != reference.force).any());
}
