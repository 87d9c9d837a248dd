// Tiling a periodic packing (src/protocols/tile.hpp): A x B copies side by side.
//
// References:
//  - translation invariance of a periodic packing: every disk of the tiled packing has the same
//    neighbours at the same minimum-image separations as its original, so its force and torque
//    are the original's (brute force: the model's forces recomputed on both, the pair list of the
//    tiled packing rebuilt from scratch), equal up to the summation order of the contact terms:
//    tolerance 1e-12 of the largest contact force (a sum of ~6 terms in double precision errs by
//    ~1e-15 of it);
//  - phi = (A B sum of disk areas) / (A Lx B Ly): the original's exactly, as a ratio (1e-15);
//  - contacts: exactly A B times the original's, so z is the same; the virial sums A B copies
//    of the same terms, so P = virial / (2 A B Lx Ly) agrees to rounding (1e-12 relative);
//  - every listed pair of the tiled file touches and every touching pair is listed (brute force
//    over all pairs), and each carries its original's history.
#include "models/contact_geometry.hpp"
#include "src/core/errors.hpp"
#include "src/protocols/reorder.hpp"
#include "src/protocols/tile.hpp"
#include "src/run/run_scene.hpp"
#include "tests/packing_forces.hpp"

#include <catch2/catch.hpp>

#include <filesystem>
#include <limits>
#include <numbers>

using namespace granudiff;
using namespace granudiff::testing;
namespace fs = std::filesystem;

namespace {

double disk_area(const PackingRecord& p) {
  return std::numbers::pi * p.radius.square().sum();
}

// Brute force: every pair (i < j) of the tiled packing that touches, with the minimum image.
std::vector<Pair> touching_pairs(const PackingRecord& p) {
  std::vector<Pair> out;
  const int n = static_cast<int>(p.position.cols());
  const Box box{p.lx, p.ly, true};
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const double reach = p.radius[i] + p.radius[j];
      if (separation<true>(box, p.position, i, j).r2() < reach * reach) out.push_back({i, j});
    }
  return out;
}

} // namespace

TEST_CASE("tile: A x B copies of a jammed packing have its phi, z, pressure and, disk by disk, "
          "its forces and torques",
          "[tile]") {
  const Scene base_scene = jammed_scene(64, 0.84, 3);
  PackingRecord base = prepare_packing(packing_params(base_scene), *base_scene.phi, {}).record;
  REQUIRE(base.pressure > 0); // jammed: load-bearing contacts
  set_motion(base);
  State sb;
  const double h = 5e-4; // a step's slip enters the trial histories
  const Forces fb = forces_of(base_scene, base, h, sb);
  const double fmax = base_scene.kn * std::pow(2 * 0.7 * base.max_overlap, 1.5) + 10.0;
  for (const auto& [ax, by] :
       {std::pair{1, 1}, std::pair{2, 1}, std::pair{2, 3}, std::pair{3, 2}}) {
    DYNAMIC_SECTION("copies " << ax << "x" << by) {
      const PackingRecord t = tile_packing(base, ax, by);
      const int n = 64, nt = n * ax * by;
      REQUIRE(t.position.cols() == nt);
      CHECK(t.lx == ax * base.lx);
      CHECK(t.ly == by * base.ly);
      // Species layout: all small disks first.
      CHECK((t.radius.head(nt / 2) == base.radius[0]).all());
      CHECK((t.radius.tail(nt / 2) == base.radius[n - 1]).all());
      CHECK(disk_area(t) / (t.lx * t.ly) ==
            Approx(disk_area(base) / (base.lx * base.ly)).epsilon(1e-15));
      // Listed pairs are exactly the touching ones.
      const std::vector<Pair> touch = touching_pairs(t);
      REQUIRE(touch.size() == t.pairs.size());
      for (std::size_t k = 0; k < touch.size(); ++k)
        REQUIRE((touch[k].i == t.pairs[k].i && touch[k].j == t.pairs[k].j));
      // Forces recomputed on the tiled packing; the identity of each tiled disk is found by its
      // position (tiled positions are the original's shifted by whole boxes) and velocity.
      const Scene tiled_scene = jammed_scene(nt, 0.84, 3);
      State st;
      const Forces ft = forces_of(tiled_scene, t, h, st);
      CHECK(ft.contacts == ax * by * fb.contacts);
      CHECK(ft.virial / (2 * t.lx * t.ly) ==
            Approx(fb.virial / (2 * base.lx * base.ly)).epsilon(1e-12));
      double worst = 0;
      for (int k = 0; k < nt; ++k) {
        const double xo = std::fmod(t.position(0, k), base.lx),
                     yo = std::fmod(t.position(1, k), base.ly);
        int match = -1;
        for (int i = 0; i < n; ++i)
          if (std::abs(wrap(base.position(0, i), base.lx) - xo) < 1e-9 &&
              std::abs(wrap(base.position(1, i), base.ly) - yo) < 1e-9 &&
              t.velocity(0, k) == base.velocity(0, i) && t.omega[k] == base.omega[i])
            match = i;
        REQUIRE(match >= 0);
        worst = std::max({worst, std::abs(ft.force(0, k) - fb.force(0, match)),
                          std::abs(ft.force(1, k) - fb.force(1, match)),
                          std::abs(ft.torque[k] - fb.torque[match])});
      }
      CHECK(worst <= 1e-12 * fmax);
      // The tiled histories are those the original carries on the same contacts: the trial
      // histories of the evaluation sum to A B times the original's.
      // Bound: the tiled coordinates (up to L = the tiled box) shift every separation by up to a
      // few ulps of L, and an overlap delta = R_i + R_j - r is a small difference of such
      // numbers: a history proportional to delta (on the Coulomb cap) moves by up to
      // |s| eps L / delta. The sum's deviation is bounded by 16 such terms summed over the
      // contacts; one missing or wrong history is of order |s|, far beyond it.
      double sum_t = 0, sum_b = 0, bound = 0;
      const double L = std::max(t.lx, t.ly), eps = std::numeric_limits<double>::epsilon();
      const Box tiled_box{t.lx, t.ly, true};
      for (std::size_t k = 0; k < ft.history.size(); ++k) {
        sum_t += ft.history[k];
        if (ft.history[k] == 0) continue;
        const Pair& p = st.pairs[k];
        const double delta = t.radius[p.i] + t.radius[p.j] -
                             std::sqrt(separation(tiled_box, st.position, p.i, p.j).r2());
        bound += 16 * eps * std::abs(ft.history[k]) * L / delta;
      }
      for (double s : fb.history)
        sum_b += s;
      INFO(std::setprecision(17) << "sum_t " << sum_t << ", A B sum_b " << ax * by * sum_b
                                 << ", bound " << bound);
      CHECK(std::abs(sum_t - ax * by * sum_b) <= bound);
    }
  }
}

TEST_CASE("tile: a tiled packing written to a file runs from it, and bad input is refused",
          "[tile]") {
  const fs::path dir = fs::temp_directory_path() / "granudiff_test_tile";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const Scene base_scene = jammed_scene(64, 0.84, 3);
  const PreparedPacking p = prepare_packing(packing_params(base_scene), *base_scene.phi, {});
  const std::string src = (dir / "base.h5").string(), out = (dir / "tiled.h5").string();
  write_packing(src, p.record, p.log, base_scene.resolved);
  const PackingRecord t = tile_packing(read_packing(src), 2, 2);
  write_tiled_packing(out, t, src, 2, 2, 64, p.record.preparation_key);
  const PackingRecord back = read_packing(out);
  CHECK(back.position.cols() == 256);
  CHECK(back.phi == p.record.phi);
  CHECK(back.pairs.size() == 4 * p.record.pairs.size());
  const std::string scene = "[system]\nn = 256\n[agitation]\ngamma = 1.0\nGamma = 20.0\n"
                            "[initial]\nfrom = \"" +
                            out + "\"\n[run]\nsteps = 200\nseed = 5\n";
  RunOptions o;
  const RunResult r = run_scene(parse_scene(scene, {}, "run"), o);
  CHECK(r.last_step == 200);
  CHECK(std::isfinite(r.thermo.temperature.mean));
  // Bad copies
  for (const char* bad : {"2", "0x3", "2x", "x2", "2x-1", "axb", "2x2x2"})
    CHECK_THROWS_AS(parse_copies(bad), InputError);
  CHECK(parse_copies("22x23") == std::pair{22, 23});
  fs::remove_all(dir);
}
