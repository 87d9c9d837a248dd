// Curve-ordered packings (src/protocols/reorder.hpp): renumbering disks within species blocks.
//
// References:
//  - relabelling invariance: the forces and torques of a permuted packing are the permuted forces
//    of the original (brute force: the model's forces recomputed on both, pair lists rebuilt from
//    scratch), equal up to the summation order of the contact terms: tolerance 1e-12 of the
//    largest contact force; the trial histories likewise. The history s of a pair whose order
//    swaps is kept as it is (s is symmetric in i, j: reorder.hpp); negating it instead, as a
//    sign-flip convention would, changes the torques by many orders more than that tolerance
//    (checked below, so the exact comparison has the power to see a wrong sign);
//  - statistical physics: the kicks are keyed by disk index, so a run from a renumbered packing
//    is another realisation of the same process: T and z (second-half means) over 4 seeds agree
//    within 3 combined standard errors of the seed means;
//  - two disks (one of each species) are never permuted: the order is the identity;
//  - the halves and seams (brute force from the positions): in each species block the disks of
//    the first half across the longer side come first, those within 3 R_max of a seam last in
//    their half (first in the second half), nearer the seam nearer the block's middle (in steps
//    of half a cell), and every pair a list of skin 0.3 would hold across the seams joins two
//    disks of those layers.
#include "src/protocols/reorder.hpp"
#include "src/protocols/tile.hpp"
#include "src/run/run_scene.hpp"
#include "tests/packing_forces.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <numeric>
#include <random>

using namespace granudiff;
using namespace granudiff::testing;
namespace fs = std::filesystem;

namespace {

// A random permutation that keeps each species block in place.
std::vector<int> shuffled_blocks(int n, unsigned seed) {
  std::vector<int> p(n);
  std::iota(p.begin(), p.end(), 0);
  std::mt19937 rng(seed);
  std::shuffle(p.begin(), p.begin() + n / 2, rng);
  std::shuffle(p.begin() + n / 2, p.end(), rng);
  return p;
}

double worst_difference(const Forces& a, const Forces& b, const std::vector<int>& p) {
  double worst = 0;
  for (int i = 0; i < int(p.size()); ++i)
    worst = std::max({worst, std::abs(b.force(0, p[i]) - a.force(0, i)),
                      std::abs(b.force(1, p[i]) - a.force(1, i)),
                      std::abs(b.torque[p[i]] - a.torque[i])});
  return worst;
}

} // namespace

TEST_CASE("reorder: forces, torques and histories of a permuted packing are the permuted ones, "
          "and a sign flip of swapped histories would be seen",
          "[reorder]") {
  const Scene scene = jammed_scene(128, 0.84, 4);
  PackingRecord base = prepare_packing(packing_params(scene), *scene.phi, {}).record;
  set_motion(base);
  double largest_s = 0;
  for (double s : base.history)
    largest_s = std::max(largest_s, std::abs(s));
  REQUIRE(largest_s > 1e-6); // the compression loaded the tangential springs
  const double h = 5e-4;
  State sa;
  const Forces fa = forces_of(scene, base, h, sa);
  const double fmax = scene.kn * std::pow(1.4 * base.max_overlap, 1.5) + 10.0;
  for (const unsigned seed : {1u, 2u}) {
    DYNAMIC_SECTION("shuffled within blocks, seed " << seed) {
      const std::vector<int> p = shuffled_blocks(128, seed);
      PackingRecord q = base;
      permute(q, p);
      // Blocks kept: radii unchanged.
      CHECK((q.radius == base.radius).all());
      State sb;
      const Forces fb = forces_of(scene, q, h, sb);
      REQUIRE(fb.contacts == fa.contacts);
      CHECK(worst_difference(fa, fb, p) <= 1e-12 * fmax);
      // Trial histories: pair (i, j) of the original is (p(i), p(j)) sorted in the permuted one.
      int swapped = 0;
      for (std::size_t k = 0; k < sa.pairs.size(); ++k) {
        int i = p[sa.pairs[k].i], j = p[sa.pairs[k].j];
        if (i > j) std::swap(i, j), ++swapped;
        const auto at = std::lower_bound(
            sb.pairs.begin(), sb.pairs.end(), Pair{i, j},
            [](const Pair& x, const Pair& y) { return x.i != y.i ? x.i < y.i : x.j < y.j; });
        REQUIRE(at != sb.pairs.end());
        REQUIRE((at->i == i && at->j == j));
        CHECK(std::abs(fb.history[at - sb.pairs.begin()] - fa.history[k]) <=
              1e-15 + 1e-12 * largest_s);
      }
      CHECK(swapped > 0); // the permutation exercised the swap
      // The power of the test: negate the histories of the swapped pairs.
      PackingRecord flipped = base;
      for (std::size_t k = 0; k < flipped.pairs.size(); ++k)
        if (p[flipped.pairs[k].i] > p[flipped.pairs[k].j]) flipped.history[k] = -flipped.history[k];
      permute(flipped, p);
      State sf;
      const Forces ff = forces_of(scene, flipped, h, sf);
      CHECK(worst_difference(fa, ff, p) > 1e3 * 1e-12 * fmax);
    }
  }
}

TEST_CASE("reorder: the curve order keeps species blocks and puts neighbours close in memory",
          "[reorder]") {
  const Scene scene = jammed_scene(400, 0.8, 6);
  const PackingRecord base =
      prepare_packing(packing_params(scene), *scene.phi, {}).record; // prepare orders already
  PackingRecord shuffled = base;
  permute(shuffled, shuffled_blocks(400, 9));
  PackingRecord ordered = shuffled;
  order_along_curve(ordered);
  const auto spread = [](const PackingRecord& p) {
    double sum = 0;
    int count = 0;
    for (const Pair& q : p.pairs)
      if ((q.i < 200) == (q.j < 200)) sum += q.j - q.i, ++count;
    return sum / count;
  };
  // Mean index distance of same-species contacts: curve order well below a random order, whose
  // mean |i - j| within a block of 200 is 200/3.
  INFO("mean |i - j| of contacts: shuffled " << spread(shuffled) << ", ordered "
                                             << spread(ordered));
  CHECK(spread(ordered) < 0.5 * spread(shuffled));
  CHECK(curve_order(ordered) == [] {
    std::vector<int> id(400);
    std::iota(id.begin(), id.end(), 0);
    return id;
  }());
  // Two disks, one of each species: nothing to permute.
  PackingRecord two;
  two.lx = two.ly = 10;
  two.position.resize(2, 2);
  two.position << 7, 2, 7, 2;
  two.radius.resize(2);
  two.radius << 0.5, 0.7;
  CHECK(curve_order(two) == std::vector<int>{0, 1});
}

TEST_CASE("reorder: each block is the first half across the longer side then the second, the "
          "disks by the seams beside the middle, so that pairs across the seams join only them",
          "[reorder]") {
  const Scene scene = jammed_scene(400, 0.8, 6);
  const PackingRecord base = prepare_packing(packing_params(scene), *scene.phi, {}).record;
  const auto copies = GENERATE(std::pair{2, 1}, std::pair{1, 3}, std::pair{1, 1});
  DYNAMIC_SECTION(copies.first << " x " << copies.second << " copies") {
    const PackingRecord p = tile_packing(base, copies.first, copies.second); // curve ordered
    const int n = static_cast<int>(p.position.cols());
    const int axis = p.lx >= p.ly ? 0 : 1;
    const double length = axis == 0 ? p.lx : p.ly, width = 3 * p.radius.maxCoeff();
    std::vector<int> half(n);
    std::vector<bool> by_seam(n);
    std::vector<double> to_seam(n);
    for (int i = 0; i < n; ++i) {
      const double u = wrap(p.position(axis, i), length);
      half[i] = u < length / 2 ? 0 : 1;
      to_seam[i] = std::min(std::abs(u - length / 2), std::min(u, length - u));
      by_seam[i] = to_seam[i] < width;
    }
    // Per block: the halves in order, the seam disks last in the first, first in the second.
    // rank: 0 first half away from the seams, 1 by them, 2 second half by them, 3 away; by the
    // seams, the distance's half cell (cell 1) decreasing, then increasing.
    for (const auto& [begin, end] : {std::pair{0, n / 2}, std::pair{n / 2, n}}) {
      int last_rank = 0, first_half = 0, seam_disks = 0;
      double last_step = 0;
      for (int i = begin; i < end; ++i) {
        const int rank = half[i] == 0 ? (by_seam[i] ? 1 : 0) : (by_seam[i] ? 2 : 3);
        const double step = std::floor(to_seam[i] / 0.5);
        INFO("disk " << i << " rank " << rank << " after " << last_rank << ", half cells " << step
                     << " after " << last_step);
        REQUIRE(rank >= last_rank);
        if (rank == last_rank && rank == 1) REQUIRE(step <= last_step);
        if (rank == last_rank && rank == 2) REQUIRE(step >= last_step);
        last_rank = rank;
        last_step = step;
        first_half += half[i] == 0;
        seam_disks += by_seam[i];
      }
      CHECK(first_half > (end - begin) / 3); // both halves hold disks
      CHECK(first_half < 2 * (end - begin) / 3);
      CHECK(seam_disks < (end - begin) / 2); // the layers are a minority of the block
    }
    // Every pair within R_i + R_j + 0.3 (minimum image) that joins the halves joins seam disks.
    int across = 0;
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) {
        double dx = p.position(0, i) - p.position(0, j), dy = p.position(1, i) - p.position(1, j);
        dx -= p.lx * std::round(dx / p.lx);
        dy -= p.ly * std::round(dy / p.ly);
        const double reach = p.radius[i] + p.radius[j] + 0.3;
        if (dx * dx + dy * dy >= reach * reach || half[i] == half[j]) continue;
        ++across;
        INFO("pair " << i << ", " << j);
        CHECK((by_seam[i] && by_seam[j]));
      }
    CHECK(across > 0);
  }
}

TEST_CASE("reorder: a run from a renumbered packing gives the T and z of the original within "
          "their errors",
          "[reorder]") {
  const fs::path dir = fs::temp_directory_path() / "granudiff_test_reorder";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const Scene prep = jammed_scene(256, 0.8, 8);
  const PreparedPacking p = prepare_packing(packing_params(prep), *prep.phi, {});
  PackingRecord shuffled = p.record;
  permute(shuffled, shuffled_blocks(256, 5));
  const std::string a = (dir / "ordered.h5").string(), b = (dir / "shuffled.h5").string();
  write_packing(a, p.record, p.log, prep.resolved);
  write_packing(b, shuffled, p.log, prep.resolved);
  const auto run = [&](const std::string& file, int seed) {
    const std::string scene = "[system]\nn = 256\n[agitation]\ngamma = 1.0\nGamma = 20.0\n"
                              "[initial]\nfrom = \"" +
                              file + "\"\n[run]\nsteps = 40000\nseed = " + std::to_string(seed) +
                              "\n[displacement]\nevery = 0\n";
    RunOptions o;
    return run_scene(parse_scene(scene, {}, "run"), o).thermo;
  };
  // Independent realisations (seeds), so the errors are the spread over seeds: the block errors
  // of one run understate the slow fluctuations of z.
  const int seeds = 4;
  std::vector<double> ta, tb, za, zb;
  for (int k = 0; k < seeds; ++k) {
    const ThermoSummary x = run(a, 11 + k), y = run(b, 11 + k);
    ta.push_back(x.temperature.mean), za.push_back(x.contact_number.mean);
    tb.push_back(y.temperature.mean), zb.push_back(y.contact_number.mean);
  }
  const auto mean = [](const std::vector<double>& v) {
    return std::accumulate(v.begin(), v.end(), 0.0) / v.size();
  };
  const auto error = [&](const std::vector<double>& v) {
    double m = mean(v), s2 = 0;
    for (double x : v)
      s2 += (x - m) * (x - m);
    return std::sqrt(s2 / (v.size() - 1) / v.size());
  };
  INFO("T " << mean(ta) << " +- " << error(ta) << " vs " << mean(tb) << " +- " << error(tb)
            << "; z " << mean(za) << " +- " << error(za) << " vs " << mean(zb) << " +- "
            << error(zb));
  CHECK(ta != tb); // other realisations, not the same bits
  CHECK(std::abs(mean(ta) - mean(tb)) < 3 * std::hypot(error(ta), error(tb)));
  CHECK(std::abs(mean(za) - mean(zb)) < 3 * std::hypot(error(za), error(zb)));
  fs::remove_all(dir);
}
