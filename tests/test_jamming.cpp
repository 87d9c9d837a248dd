// The pressure of Hertzian disks above jamming: P ~ (phi - phi_J)^{3/2}.
//
// Reference: O'Hern, Silbert, Liu, Nagel, Phys. Rev. E 68, 011306 (2003): for a pair potential
// ~ delta^alpha the pressure of a jammed packing rises as (phi - phi_J)^{alpha - 1}; Hertz in 2D
// (force Kn delta^{3/2}, alpha = 5/2) gives the exponent 3/2, a Hookean contact 1. The contact
// law's exponent survives friction (the tangential springs scale as Kt delta^{1/2} too).
//
// Measurement: 4 packings of N = 128 (seeds 1 to 4) compressed by the preparation protocol
// (steps of 1e-3 near jamming, FIRE to 1e-4) up to P / Kn = 1e-3. Each seed's final jammed
// branch (P / Kn > 1e-6 from its first point on) is fitted with log P = a + b log(phi - phi_J),
// phi_J free in the bracket [last unjammed phi, first jammed phi] (a grid of 1e-6), b by least
// squares. Tolerance: the mean exponent over the 4 seeds within 1.5 +- 0.2. Rearrangements of a
// small packing make single-seed exponents scatter (1.47 to 1.61 measured for these seeds at
// N = 128; up to +- 0.35 at N = 256, where more rearrangements fall in the range), so the
// assertion is on the mean, and each seed is only required to lie within 1.5 +- 0.4. A Hookean
// law (b = 1) fails by 0.5.
//
// phi_J, reference: the README "Jamming point" table, N = 256, mu = 0.1, prepare.dphi = 1e-3 (the
// same protocol, measured by `granudiff jam` over 10 other seeds): 0.8204 +- 0.0012, single
// packings spread 0.0037, which shrinks as N^{-1/2} (README), so 0.0037 sqrt(2) at N = 128. The
// fit's phi_J lies in the bracket below the jam command's first jammed phi, at most one
// compression step (1e-3) lower. Tolerances: each seed within 3 spreads (+ 1e-3) of 0.8204; the
// mean of the 4 seeds within 3 standard errors of the difference, 3 sqrt(spread^2 / 4 +
// 0.0012^2) (+ 1e-3). Measured: 0.825, 0.819, 0.8155, 0.8102 (mean 0.8174).
#include "src/protocols/compress.hpp"
#include "src/run/run_scene.hpp"
#include "src/scene/scene.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

using namespace granudiff;

namespace {

struct BranchFit {
  double phi_J = 0, exponent = 0, rms = 0;
  int points = 0;
};

BranchFit fit_seed(std::uint64_t seed) {
  const Scene scene = parse_scene("[system]\nn = 128\n[run]\nseed = " + std::to_string(seed) + "\n",
                                  {}, "jamming test", ScenePurpose::jam);
  const double threshold = 1e-6, stop = 1e-3;
  Packing packing(packing_params(scene));
  std::vector<double> phi, pressure;
  double last_unjammed = 0;
  compress(packing, 0.9, [&](const CompressionStep& s) {
    const double p = s.measures.pressure / scene.kn;
    if (p > threshold) {
      phi.push_back(s.measures.phi);
      pressure.push_back(p);
    } else {
      phi.clear();
      pressure.clear();
      last_unjammed = s.measures.phi;
    }
    return p < stop;
  });
  // A fit of a, b and phi_J needs more points than parameters.
  REQUIRE(phi.size() >= 3);
  BranchFit best;
  best.points = static_cast<int>(phi.size());
  double best_r = INFINITY;
  for (double c = last_unjammed; c < phi.front(); c += 1e-6) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    const double n = phi.size();
    for (std::size_t i = 0; i < phi.size(); ++i) {
      const double x = std::log(phi[i] - c), y = std::log(pressure[i]);
      sx += x, sy += y, sxx += x * x, sxy += x * y;
    }
    const double b = (n * sxy - sx * sy) / (n * sxx - sx * sx), a = (sy - b * sx) / n;
    double r = 0;
    for (std::size_t i = 0; i < phi.size(); ++i) {
      const double e = std::log(pressure[i]) - a - b * std::log(phi[i] - c);
      r += e * e;
    }
    if (r < best_r) best_r = r, best.phi_J = c, best.exponent = b, best.rms = std::sqrt(r / n);
  }
  return best;
}

} // namespace

TEST_CASE("jamming: Hertzian pressure rises as (phi - phi_J)^{3/2} above jamming", "[jam]") {
  const double readme_phi_J = 0.8204, readme_error = 0.0012, readme_spread_256 = 0.0037;
  const double spread = readme_spread_256 * std::sqrt(256.0 / 128.0), step = 1e-3;
  double mean = 0, mean_phi_J = 0;
  const int seeds = 4;
  for (int seed = 1; seed <= seeds; ++seed) {
    const BranchFit f = fit_seed(seed);
    INFO("seed " << seed << ": phi_J " << f.phi_J << ", exponent " << f.exponent << ", rms "
                 << f.rms << " over " << f.points << " points");
    CHECK(f.points >= 12); // the branch spans a decade and a half of phi - phi_J
    CHECK(f.exponent == Approx(1.5).margin(0.4));
    CHECK(std::abs(f.phi_J - readme_phi_J) < 3 * spread + step);
    mean += f.exponent / seeds;
    mean_phi_J += f.phi_J / seeds;
  }
  INFO("mean exponent " << mean);
  CHECK(mean == Approx(1.5).margin(0.2));
  INFO("mean phi_J " << mean_phi_J << ", README " << readme_phi_J << " +- " << readme_error);
  CHECK(std::abs(mean_phi_J - readme_phi_J) <
        3 * std::sqrt(spread * spread / seeds + readme_error * readme_error) + step);
}
