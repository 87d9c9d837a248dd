// The displacement observer (src/observables/displacement.hpp) and its fits
// (src/observables/diffusion_fit.hpp).
//  (a) the correlator against brute force on a random walk of 7 disks, 3000 samples: every lag,
//      origin count and moment (all, small, large) equal to relative 1e-12, block errors to
//      1e-9 (a spread of nearly equal block means: cancellation);
//  (b) a rigid translation of all disks changes no centre-of-mass-removed moment (relative
//      1e-12) and does change the raw ones;
//  (c) free Langevin disks (verlet, no contacts): <d^2>(t) against the exact discrete result of
//      the AR(1) velocity within 4 standard errors at lags from ballistic to diffusive, alpha_2
//      within 4 standard errors of 0 at long lags, the fitted D within 4 standard errors of
//      (1 - 1/N) T / (m gamma), x within 4 standard errors of 2, no subdiffusive stretch;
//  (d) the fits on a synthetic curve with a subdiffusive stretch: eta2, D, t_cross;
//  (e) the correlator's per-origin sums bit for bit those of its first implementation (the plain
//      loop over d = r - r0, kept here verbatim as the reference), on 1 and 2 threads.
#include "src/core/block_stats.hpp"
#include "src/core/lag_grid.hpp"
#include "src/core/threads.hpp"
#include "src/io/group.hpp"
#include "src/io/hdf5_file.hpp"
#include "src/observables/displacement.hpp"
#include "src/run/run_scene.hpp"
#include "src/scene/scene.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <random>
#include <sstream>

using namespace granudiff;
using C = DisplacementCorrelator;

namespace {

// A random walk of n disks, `samples` frames, steps uniform in [-1, 1] (large disks slower).
std::vector<Eigen::Array2Xd> random_walk(int n, int samples, std::uint64_t seed) {
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Eigen::Array2Xd> out(samples, Eigen::Array2Xd(2, n));
  for (int i = 0; i < n; ++i)
    out[0].col(i) << 10 * u(gen), 10 * u(gen);
  for (int j = 1; j < samples; ++j)
    for (int i = 0; i < n; ++i)
      out[j].col(i) = out[j - 1].col(i) + (i < n / 2 ? 1.0 : 0.6) * Eigen::Array2d(u(gen), u(gen));
  return out;
}

bool close(double a, double b, double rel = 1e-12) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  return std::abs(a - b) <= rel * std::max(std::abs(a), std::abs(b)) + 1e-300;
}

} // namespace

TEST_CASE("displacement: the correlator equals brute force at every lag", "[displacement]") {
  const int n = 7, J = 3000;
  const auto r = random_walk(n, J, 42);
  C c(n, 8);
  for (const auto& frame : r)
    c.add(frame);
  REQUIRE(c.samples() == J);
  // The grid: 1, 2, 3, 4, 6, 7, 10, 13, ... ascending, each lag a multiple of its level's stride
  // and within 5% of a point 10^(i/8); every grid point the samples reach, and no other.
  const auto& lags = c.lags();
  REQUIRE(lags.size() >= 25);
  CHECK(lags.front() == 1);
  CHECK(lags == C::lag_grid(J - 1, 8));
  CHECK(lags.back() == 2400); // 10^(27/8) = 2371 to the stride 100; 10^(28/8) = 3162 > 2999
  // Blocks: B = 128, the least power of 2 with the newest origin, J - 2, below 32 B.
  const std::int64_t B = 128;
  CHECK(c.block_samples() == B);
  for (std::size_t l = 0; l + 1 < lags.size(); ++l) {
    const std::int64_t stride = std::int64_t(std::pow(10, lag_level(lags[l])));
    CHECK(lags[l] % stride == 0);
    CHECK(lags[l + 1] > lags[l]);
    const double i = std::round(8 * std::log10(double(lags[l])));
    CHECK(std::abs(lags[l] / std::pow(10, i / 8) - 1) < 0.05 + 0.5 / lags[l]);
  }
  const int half = n / 2;
  for (std::size_t l = 0; l < lags.size(); ++l) {
    const std::int64_t lag = lags[l];
    const std::int64_t stride = std::int64_t(std::pow(10, lag_level(lag)));
    // Brute force: per-origin disk means over all origins o = 0, stride, ... with o + lag < J.
    std::vector<double> per_block_sum(C::kBlocks * int(C::groups) * C::moments, 0.0);
    std::vector<std::int64_t> per_block_count(C::kBlocks, 0);
    std::vector<double> total(int(C::groups) * C::moments, 0.0);
    std::int64_t count = 0;
    for (std::int64_t o = 0; o + lag < J; o += stride) {
      const Eigen::Array2Xd d = r[o + lag] - r[o];
      const Eigen::Array2d cm = d.rowwise().mean();
      double m[C::groups][C::moments] = {};
      for (int i = 0; i < n; ++i) {
        const double x = d(0, i) - cm(0), y = d(1, i) - cm(1), s2 = x * x + y * y;
        const double raw = d.col(i).square().sum();
        const double v[C::moments] = {x * x, y * y, s2, s2 * s2, s2 * s2 * s2, raw, raw * raw};
        for (int q = 0; q < C::moments; ++q) {
          m[C::all][q] += v[q] / n;
          m[i < half ? C::small : C::large][q] += v[q] / (i < half ? half : n - half);
        }
      }
      const int b = int(o / B);
      for (int g = 0; g < C::groups; ++g)
        for (int q = 0; q < C::moments; ++q) {
          total[g * C::moments + q] += m[g][q];
          per_block_sum[(b * C::groups + g) * C::moments + q] += m[g][q];
        }
      ++per_block_count[b];
      ++count;
    }
    INFO("lag " << lag << " (stride " << stride << ")");
    CHECK(c.origins(l) == count);
    CHECK(count == (J - 1 - lag) / stride + 1);
    for (int g = 0; g < C::groups; ++g)
      for (int q = 0; q < C::moments; ++q) {
        INFO("group " << g << ", moment " << q);
        CHECK(close(c.mean(l, g, q), total[g * C::moments + q] / count));
        std::vector<double> means;
        for (int b = 0; b < C::kBlocks; ++b)
          if (per_block_count[b] > 0)
            means.push_back(per_block_sum[(b * C::groups + g) * C::moments + q] /
                            per_block_count[b]);
        CHECK(close(c.error(l, g, q), mean_error(means).error, 1e-9));
      }
  }
  // Memory is bounded by the levels: 3 levels (strides 1, 10, 100) for lags up to 2999.
  CHECK(lag_level(lags.back()) == 2);
}

namespace {

// The first correlator's arithmetic for one origin, verbatim (src/observables/displacement.cpp
// before its loop was rewritten without temporaries and threaded over lags): the per-origin
// disk means it added to its sums.
void first_sums(const Eigen::Array2Xd& r, const Eigen::Array2Xd& r0,
                double out[C::groups][C::moments]) {
  const int n_ = int(r.cols()), half = n_ / 2;
  const double size[C::groups] = {double(n_), double(half), double(n_ - half)};
  const Eigen::Array2Xd d = r - r0;
  const double cx = d.row(0).mean(), cy = d.row(1).mean();
  double m[C::groups][C::moments] = {};
  for (int i = 0; i < n_; ++i) {
    const double x = d(0, i) - cx, y = d(1, i) - cy;
    const double x2 = x * x, y2 = y * y, s2 = x2 + y2;
    const double raw2 = d(0, i) * d(0, i) + d(1, i) * d(1, i);
    const double v[C::moments] = {x2, y2, s2, s2 * s2, s2 * s2 * s2, raw2, raw2 * raw2};
    double* g = m[i < half ? C::small : C::large];
    for (int q = 0; q < C::moments; ++q)
      g[q] += v[q];
  }
  for (int q = 0; q < C::moments; ++q) {
    const double total = m[C::small][q] + m[C::large][q];
    out[C::all][q] = total / size[C::all];
    out[C::small][q] = half > 0 ? m[C::small][q] / size[C::small] : 0.0;
    out[C::large][q] = m[C::large][q] / size[C::large];
  }
}

} // namespace

TEST_CASE("displacement: the correlator's sums are bit for bit its first implementation's",
          "[displacement]") {
  // Reference: first_sums above, the loop the observer's output files were written with. With
  // 33 samples the blocks are single origins (B = 1), so block_mean(l, b) is the sum of origin b
  // alone: every lag, origin, group and moment must equal the reference exactly (==), on 1 and 2
  // threads (the lags of a sample are shared out over the threads; 1000 disks are enough for
  // the threaded loop). A product fused into its sum where the first loop did not fuse it, or a
  // sum in another order, changes the last bits of most of them. Exact in the Release builds
  // (native and portable), where first_sums is compiled as the first correlator was; the
  // sanitizer build (-O1) fuses no product in first_sums, so there the sums must agree to 4 eps
  // relative only.
#if defined(GRANUDIFF_SANITIZE_BUILD)
  const double tolerance = 4 * std::numeric_limits<double>::epsilon();
#else
  const double tolerance = 0;
#endif
  for (int n : {7, 1000}) {
    const int J = 33;
    const auto r = random_walk(n, J, 5);
    for (int threads : {1, 2}) {
      use_threads(ThreadChoice{threads, "test"});
      C c(n, 8);
      for (const auto& frame : r)
        c.add(frame);
      use_threads(ThreadChoice{1, "test"});
      REQUIRE(c.block_samples() == 1);
      long compared = 0, differ = 0;
      for (std::size_t l = 0; l < c.lags().size(); ++l)
        for (int o = 0; o + c.lags()[l] < J; ++o) {
          double want[C::groups][C::moments];
          first_sums(r[o + c.lags()[l]], r[o], want);
          REQUIRE(c.origins(l, o) == 1);
          for (int g = 0; g < C::groups; ++g)
            for (int q = 0; q < C::moments; ++q) {
              ++compared;
              const double got = c.block_mean(l, o, g, q);
              if (!(std::abs(got - want[g][q]) <= tolerance * std::abs(want[g][q]))) ++differ;
            }
        }
      INFO(n << " disks, " << threads << " threads: " << differ << " of " << compared
             << " sums differ from the first implementation's");
      CHECK(compared > 1000);
      CHECK(differ == 0);
    }
  }
}

TEST_CASE("displacement: a correlator saved and continued equals one run straight through",
          "[displacement]") {
  // Reference: the same correlator fed every sample without a break. Saved after J1 samples
  // (before and after the level opened at 1000 and a block merge) and loaded into a fresh one,
  // then continued to J2: every mean and error equal exactly (bit for bit).
  const int n = 5, J2 = 2500;
  const auto r = random_walk(n, J2, 11);
  C straight(n, 8);
  for (const auto& frame : r)
    straight.add(frame);
  for (int J1 : {1, 999, 1001, 1700}) {
    C first(n, 8);
    for (int j = 0; j < J1; ++j)
      first.add(r[j]);
    Archive a;
    first.save(a);
    C continued;
    continued.load(a);
    for (int j = J1; j < J2; ++j)
      continued.add(r[j]);
    INFO("saved after " << J1 << " samples");
    REQUIRE(continued.lags() == straight.lags());
    CHECK(continued.block_samples() == straight.block_samples());
    bool equal = true;
    for (std::size_t l = 0; l < straight.lags().size(); ++l)
      for (int g = 0; g < C::groups; ++g)
        for (int q = 0; q < C::moments; ++q) {
          const double a1 = continued.mean(l, g, q), b1 = straight.mean(l, g, q);
          const double a2 = continued.error(l, g, q), b2 = straight.error(l, g, q);
          if (!(a1 == b1) || !(a2 == b2 || (std::isnan(a2) && std::isnan(b2)))) equal = false;
        }
    CHECK(equal);
  }
}

TEST_CASE("displacement: a rigid translation leaves the centre-of-mass-removed moments",
          "[displacement]") {
  const int n = 7, J = 1500;
  const auto r = random_walk(n, J, 7);
  std::mt19937_64 gen(3);
  std::normal_distribution<double> drift(0, 3);
  C plain(n, 8), moved(n, 8);
  Eigen::Array2d shift(0, 0);
  for (const auto& frame : r) {
    plain.add(frame);
    shift += Eigen::Array2d(drift(gen), drift(gen)); // a drifting frame, same for every disk
    moved.add(frame.colwise() + shift);
  }
  int raw_changed = 0;
  for (std::size_t l = 0; l < plain.lags().size(); ++l)
    for (int g = 0; g < C::groups; ++g) {
      for (int q : {C::dx2, C::dy2, C::d2, C::d4, C::d6}) {
        INFO("lag " << plain.lags()[l] << ", group " << g << ", moment " << q);
        // To rounding (relative 1e-12; the shift reaches ~100, positions carry 1e-16 each).
        CHECK(close(plain.mean(l, g, q), moved.mean(l, g, q), 1e-12));
      }
      if (std::abs(moved.mean(l, g, C::d2_raw) / plain.mean(l, g, C::d2_raw) - 1) > 0.1)
        ++raw_changed;
    }
  CHECK(raw_changed == int(plain.lags().size()) * C::groups); // every raw <d^2> moved
}

namespace {

// 256 disks on a lattice of spacing 20 in a periodic box: the rms displacement over the run is
// about 3, so they never touch. Verlet: with F = 0 each velocity component is the AR(1) process
// v' = rho v + sqrt(Gamma dt) R_c / m, rho = exp(-gamma dt), and x' = x + dt v.
struct FreeDisks {
  int side = 16;
  double spacing = 20, gamma = 1, Gamma = 5e-4, dt = 0.2, mass = 1; // gamma dt = 0.2
  int n() const { return side * side; }
  Scene scene(std::int64_t steps) const {
    std::ostringstream t;
    t.precision(17);
    t << "[system]\nn = " << n() << "\nbox = [" << side * spacing << ", " << side * spacing
      << "]\n[contact]\nmu = 0.0\ngamma_n = 0.0\n[agitation]\ngamma = " << gamma
      << "\nGamma = " << Gamma << "\n[initial]\nposition = [";
    for (int k = 0; k < n(); ++k)
      t << (k ? ", " : "") << "[" << (k % side + 0.5) * spacing << ", "
        << (k / side + 0.5) * spacing << "]";
    t << "]\n[integrator]\nstepper = \"verlet\"\ndt = " << dt << "\n[run]\nsteps = " << steps
      << "\nseed = 20261215\n[displacement]\nevery = 1\n";
    return parse_scene(t.str(), {}, "displacement test");
  }
  double rho() const { return std::exp(-gamma * dt); }
  // The exact stationary <v^2> of verlet's scheme (both components) and T = m <v^2> / 2.
  double v2() const { return Gamma * dt / (mass * mass * (1 - rho() * rho())); }
  double temperature() const { return mass * v2() / 2; }
  // The exact <d^2> after k steps: 2 components of dt^2 var [k (1 + rho) / (1 - rho)
  // - 2 rho (1 - rho^k) / (1 - rho)^2], var = <v^2> / 2.
  double d2(std::int64_t k) const {
    const double r = rho();
    return dt * dt * v2() *
           (k * (1 + r) / (1 - r) - 2 * r * (1 - std::pow(r, double(k))) / ((1 - r) * (1 - r)));
  }
};

} // namespace

TEST_CASE("displacement: free Langevin disks follow the exact mean-squared displacement",
          "[displacement]") {
  const FreeDisks f;
  const std::int64_t steps = 80000, equilibrate = 100; // gamma t = 16000 after 20 relaxation times
  const Scene scene = f.scene(steps);
  Simulation sim = build_simulation(scene);
  for (int k = 0; k < equilibrate; ++k)
    sim.stepper->step(sim.state, *sim.model);
  DisplacementObserver ob(scene.observer_params().section<DisplacementParams>("displacement"));
  const std::vector<ContactEvent> none;
  const std::int64_t first = sim.state.step;
  ob.begin({*sim.model, first, first + steps, scene.integrator.dt, scene.seed}, nullptr);
  const auto sample = [&] {
    if (ob.wants(sim.state.step)) ob.observe({sim.state, *sim.model, nullptr, none});
  };
  sample();
  for (std::int64_t k = 0; k < steps; ++k) {
    sim.stepper->step(sim.state, *sim.model);
    sample();
  }
  check_stable(sim, sim.state.step);
  REQUIRE(sim.model->neighbour_builds() >= 1);
  const C& c = ob.correlator();
  REQUIRE(c.samples() == steps + 1);

  // <d^2>(t), raw and with the centre of mass removed ((1 - 1/N) of it for independent disks),
  // at lags from 1 step (gamma t = 0.2, ballistic) to 4200 steps (gamma t = 840 < run / 16;
  // beyond a block of origins, run / 16, the block errors are too small: displacement.hpp).
  const double n = f.n(), com = 1 - 1 / n;
  int checked = 0;
  for (std::size_t l = 0; l < c.lags().size(); ++l) {
    const std::int64_t k = c.lags()[l];
    if (k != 1 && k != 4 && k != 10 && k != 56 && k != 100 && k != 560 && k != 4200) continue;
    const double exact = f.d2(k);
    INFO("lag " << k << " steps: <d^2> " << c.mean(l, C::all, C::d2) << " +- "
                << c.error(l, C::all, C::d2) << ", raw " << c.mean(l, C::all, C::d2_raw) << " +- "
                << c.error(l, C::all, C::d2_raw) << ", exact " << exact << " (continuum "
                << 4 * f.temperature() / f.gamma *
                       (k * f.dt - (1 - std::exp(-f.gamma * k * f.dt)) / f.gamma)
                << ")");
    CHECK(std::abs(c.mean(l, C::all, C::d2_raw) - exact) < 4 * c.error(l, C::all, C::d2_raw));
    CHECK(std::abs(c.mean(l, C::all, C::d2) - com * exact) < 4 * c.error(l, C::all, C::d2));
    for (int g : {C::small, C::large})
      CHECK(std::abs(c.mean(l, g, C::d2_raw) - exact) < 4 * c.error(l, g, C::d2_raw));
    CHECK(c.mean(l, C::all, C::dx2) + c.mean(l, C::all, C::dy2) ==
          Approx(c.mean(l, C::all, C::d2)).epsilon(1e-12));
    ++checked;
  }
  CHECK(checked == 7);

  // The written /displacement/alpha2 (all disks, small, large): the 2D non-Gaussian parameter
  // <d^4> / (2 <d^2>^2) - 1 of the written d2 and d4 at every lag (the same doubles: within
  // 4 ulps of the ratio), and, the reference, 0 for these Gaussian displacements at lags from
  // 100 steps to run / 16 (within 4 block errors, the blocks' alpha_2 from the correlator;
  // beyond run / 16 the block errors are too small, as for <d^2> above).
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / "granudiff_test_displacement_alpha2.h5";
  std::filesystem::remove(file);
  ob.write(io::Group(h5::create_file(file.string())).group("displacement"));
  const h5::Handle h = h5::open_file_readonly(file.string());
  const auto lag_steps = h5::read_ints(h.get(), "displacement/lag_steps").data;
  std::map<long long, std::size_t> lag_index; // written lag -> correlator lag
  for (std::size_t l = 0; l < c.lags().size(); ++l)
    if (c.origins(l) > 0) lag_index[c.lags()[l]] = l;
  REQUIRE(lag_steps.size() == lag_index.size());
  int long_lags = 0;
  for (const std::string group : {"displacement", "displacement/small", "displacement/large"}) {
    const auto alpha2 = h5::read_doubles(h.get(), group + "/alpha2").data;
    const auto d2 = h5::read_doubles(h.get(), group + "/d2").data;
    const auto d4 = h5::read_doubles(h.get(), group + "/d4").data;
    REQUIRE(alpha2.size() == lag_steps.size());
    for (std::size_t j = 0; j < lag_steps.size(); ++j) {
      const double ratio = d4[j] / (2 * d2[j] * d2[j]);
      INFO(group << " lag " << lag_steps[j] << ": alpha2 " << alpha2[j] << ", from d2 and d4 "
                 << ratio - 1);
      CHECK(std::abs(alpha2[j] - (ratio - 1)) <=
            4 * std::numeric_limits<double>::epsilon() * ratio);
      if (group != "displacement" || lag_steps[j] < 100 || lag_steps[j] > steps / 16) continue;
      const std::size_t l = lag_index.at(lag_steps[j]);
      std::vector<double> a;
      for (int b = 0; b < C::kBlocks; ++b)
        if (c.origins(l, b) > 0) {
          const double m2 = c.block_mean(l, b, C::all, C::d2);
          a.push_back(c.block_mean(l, b, C::all, C::d4) / (2 * m2 * m2) - 1);
        }
      const MeanError ae = mean_error(a);
      INFO("block error " << ae.error);
      CHECK(std::abs(alpha2[j]) < 4 * ae.error);
      ++long_lags;
    }
  }
  CHECK(long_lags >= 10);
  std::filesystem::remove(file);

  // D against T / (m gamma) with the scheme's exact T, times 1 - 1/N (centre of mass removed).
  // verlet's exact long-time D differs from T / (m gamma) by gamma dt (1 + rho) / (2 (1 - rho))
  // - 1 = 0.33%, far below the error.
  const DiffusionFit fit = ob.fit();
  const double D = com * f.temperature() / (f.mass * f.gamma);
  INFO("D = " << fit.D << " +- " << fit.D_error << " over [" << fit.t0 << ", " << fit.t1
              << "], expected " << D << "; slope " << fit.slope << " +- " << fit.slope_error
              << "; x = " << fit.d4.exponent << " +- " << fit.d4.exponent_error << "; eta2 "
              << fit.subdiffusive.exponent);
  CHECK(fit.t1 <= steps * f.dt / 16);
  CHECK(fit.t0 == Approx(fit.t1 / 10).epsilon(0.1));
  CHECK(fit.D_error > 0);
  CHECK(fit.D_error < 0.05 * D);
  CHECK(std::abs(fit.D - D) < 4 * fit.D_error);
  // The seed's convention <d^2> ~ D_seed t (2D): D_seed = 4 T / (m gamma) (1 - 1/N).
  CHECK(std::abs(fit.D_seed() - 4 * D) < 4 * fit.D_seed_error());
  CHECK(fit.D_seed_error() > 0);
  CHECK(std::abs(fit.d4.exponent - 2) < 4 * fit.d4.exponent_error);
  CHECK_FALSE(fit.not_diffusive);
  CHECK(std::isnan(fit.subdiffusive.exponent)); // no subdiffusive stretch
  CHECK(fit.method == "window");                // and so no crossover fit
  CHECK(std::isnan(fit.t_cross));
}

TEST_CASE("displacement: the fits find a subdiffusive stretch, its exponent and the crossover",
          "[displacement]") {
  // A synthetic <d^2> = [1 / (b t^2) + 1 / (A t^eta)]^-1 + 4 D t: ballistic below t ~ 0.017, a
  // stretch A t^0.3 until it meets 4 D t at t_cross = (A / 4 D)^(1 / 0.7) = 2660, diffusive
  // after. 8 blocks, each the curve times (1 + 0.003 g), g standard normal; <d^4> = 2 <d^2>^2
  // per block. References: the generating eta = 0.3 and t_cross within the bias of the
  // crossovers at the stretch's ends (eta2 within 0.05, t_cross within a factor 2), D within 2%.
  const double b = 100, A = 0.1, eta = 0.3, D = 1e-4;
  DiffusionCurves c;
  c.run_time = 1.6e7; // the long-time range is then [1e5, 1e6]
  std::mt19937_64 gen(11);
  std::normal_distribution<double> g(0, 1);
  c.d2_blocks.assign(8, {});
  c.d4_blocks.assign(8, {});
  for (int i = -16; i <= 48; ++i) {
    const double t = std::pow(10.0, i / 8.0);
    const double d2 = 1 / (1 / (b * t * t) + 1 / (A * std::pow(t, eta))) + 4 * D * t;
    std::vector<double> blocks2, blocks4;
    for (int k = 0; k < 8; ++k) {
      const double v = d2 * (1 + 0.003 * g(gen));
      c.d2_blocks[k].push_back(v);
      c.d4_blocks[k].push_back(2 * v * v);
      blocks2.push_back(v);
      blocks4.push_back(2 * v * v);
    }
    c.t.push_back(t);
    const MeanError m2 = mean_error(blocks2), m4 = mean_error(blocks4);
    c.d2.push_back(m2.mean);
    c.d2_error.push_back(m2.error);
    c.d4.push_back(m4.mean);
    c.d4_error.push_back(m4.error);
  }
  const DiffusionFit f = fit_diffusion(c);
  const PowerLaw& s = f.subdiffusive;
  INFO("D " << f.D << " +- " << f.D_error << " over [" << f.t0 << ", " << f.t1 << "]; eta2 "
            << s.exponent << " +- " << s.exponent_error << ", A " << s.prefactor << " +- "
            << s.prefactor_error << " over [" << s.t0 << ", " << s.t1 << "]; t_cross " << f.t_cross
            << "; x " << f.d4.exponent << " +- " << f.d4.exponent_error);
  CHECK(f.t1 == Approx(1e6));
  CHECK(f.t0 == Approx(1e5));
  CHECK(f.D == Approx(D).epsilon(0.02));
  CHECK(f.D_error > 0);
  // A t^0.3 still adds to 4 D t there: the log slope is 0.98, below 1 by far more than its
  // error but within the tolerance 0.05, so the window counts as diffusive; its D is 1-2% high
  // (the additive shape, README "The D fit"). D itself is the crossover fit's.
  CHECK(f.slope < 0.99);
  CHECK(f.slope > 0.95);
  CHECK_FALSE(f.not_diffusive);
  CHECK(f.method == "crossover");
  // The crossover form holds A t^0.3 + 4 D t exactly (beta = 1 - eta = 0.7, t_x = 2660); the
  // ballistic head biases it a little (measured: D +0.14%, t_x +1.6%, eta +0.002, beta +0.005;
  // tolerances 3 times that).
  // The reported D is the crossover fit's: within its bias of the generating D, which the
  // window's D (1-2% high) is not.
  CHECK(f.D == Approx(D).epsilon(0.005));
  CHECK(f.crossover.D == Approx(D).epsilon(0.005));
  CHECK(f.crossover.t_x == Approx(2660).epsilon(0.05));
  CHECK(f.crossover.eta == Approx(eta).margin(0.006));
  CHECK(f.crossover.beta == Approx(1 - eta).margin(0.015));
  CHECK(f.D_window > D);
  CHECK(f.D_window == Approx(D).epsilon(0.03));
  REQUIRE(std::isfinite(s.exponent));
  CHECK(std::abs(s.exponent - eta) < 0.05);
  CHECK(s.exponent_error > 0);
  CHECK(s.t0 > 0.017);
  CHECK(s.t1 < 2660);
  CHECK(s.t1 / s.t0 > 100); // two decades at least
  // t_cross is where the two fitted laws meet; eta2's crossover bias (0.35 for 0.3) moves it
  // by a factor ((A / 4 D)^(1 / (1 - eta2)) is steep in eta2): within a factor 2 of 2660.
  CHECK(f.t_cross == Approx(std::pow(s.prefactor / (4 * f.D_window), 1 / (1 - s.exponent))));
  CHECK(std::abs(std::log(f.t_cross / 2660)) < std::log(2.0));
  // d4 = 2 d2^2 block by block: x = 2 slope (up to the weights, d4's errors are not exactly
  // twice d2's relative ones).
  CHECK(std::abs(f.d4.exponent - 2 * f.slope) < 1e-3);
}
