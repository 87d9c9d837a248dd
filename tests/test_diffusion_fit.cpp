// The D fits of src/observables/diffusion_fit.hpp on curves of known D built analytically: the
// two-sided not_diffusive flag, t_cross, the fit window and tolerance keys, the crossover fit,
// and the bias of both D methods against the run length (the README's table, "The D fit":
// `build/tests/test_diffusion_fit "[bias]"` prints it).
#include "src/core/block_stats.hpp"
#include "src/core/errors.hpp"
#include "src/observables/diffusion_fit.hpp"
#include "src/observables/displacement.hpp"
#include "src/scene/reader.hpp"

#include <catch2/catch.hpp>

#include <cstdio>
#include <functional>
#include <random>

using namespace granudiff;

namespace {

using Shape = std::function<double(double)>;

// Shapes with t_x = 1 and 4 D = 1 (so D = 1/4), from t^(1/2) to t (the seed's Eq. g).
double sharp(double t) { // the crossover form with beta = 2
  return CrossoverFit::model(t, 0.25, 1, 0.5, 2);
}
double additive(double t) { // t^(1/2) + t: the crossover form with beta = 1/2
  return std::sqrt(t) + t;
}
// Outside the crossover form: the local slope goes from 1/2 to 1 as an error function of ln t,
// s(u) = 1/2 + Phi(u) / 2; integrated, ln <d^2> = u / 2 + (u Phi(u) + phi(u)) / 2.
double erf_slope(double t) {
  const double u = std::log(t), Phi = 0.5 * std::erfc(-u / std::sqrt(2.0));
  const double phi = std::exp(-u * u / 2) / std::sqrt(2 * M_PI);
  return std::exp(0.5 * u + 0.5 * (u * Phi + phi));
}
// A ballistic head joined harmonically: 1 / (1 / (b t^2) + 1 / shape), ending (b t^2 = t^(1/2))
// at t_b = 1e-3 t_x.
Shape with_head(Shape f) {
  const double b = std::pow(1e-3, -1.5);
  return [f, b](double t) { return 1 / (1 / (b * t * t) + 1 / f(t)); };
}

// The curve on 8 lags per decade from 1e-5 to the run length R; 8 fit blocks. noise = 0: every
// block is the exact curve (lag errors 1% x sqrt(16 t / R) for the weights, fit errors 0).
// noise > 0: block k is the curve times (1 + sqrt(8) r(t) e_k(t)), r(t) = noise (0.3 + sqrt(16 t
// / R)) the relative error of the mean, e_k an AR(1) sequence over the lags (correlation 0.9
// between neighbours: the lags of one block share their trajectory); <d^4> = 2 <d^2>^2.
DiffusionCurves make_curves(const Shape& f, double R, double noise = 0, std::uint64_t seed = 1) {
  constexpr int K = 8;
  constexpr double rho = 0.9;
  DiffusionCurves c;
  c.run_time = R;
  c.d2_blocks.assign(K, {});
  c.d4_blocks.assign(K, {});
  std::mt19937_64 gen(seed);
  std::normal_distribution<double> g(0, 1);
  std::vector<double> e(K);
  for (double& v : e)
    v = g(gen);
  for (int i = -40;; ++i) {
    const double t = std::pow(10.0, i / 8.0);
    if (t > R * (1 + 1e-12)) break;
    const double v = f(t), root = std::sqrt(16 * t / R);
    std::vector<double> b2(K), b4(K);
    for (int k = 0; k < K; ++k) {
      e[k] = rho * e[k] + std::sqrt(1 - rho * rho) * g(gen);
      b2[k] = v * (1 + std::sqrt(double(K)) * noise * (0.3 + root) * e[k]);
      b4[k] = 2 * b2[k] * b2[k];
      c.d2_blocks[k].push_back(b2[k]);
      c.d4_blocks[k].push_back(b4[k]);
    }
    c.t.push_back(t);
    if (noise > 0) {
      const MeanError m2 = mean_error(b2), m4 = mean_error(b4);
      c.d2.push_back(m2.mean), c.d2_error.push_back(m2.error);
      c.d4.push_back(m4.mean), c.d4_error.push_back(m4.error);
    } else {
      c.d2.push_back(v), c.d2_error.push_back(0.01 * root * v);
      c.d4.push_back(2 * v * v), c.d4_error.push_back(0.02 * root * 2 * v * v);
    }
  }
  return c;
}

// Free Langevin disks, D = 1, gamma = 1: <d^2> = 4 (t - 1 + e^-t).
double langevin(double t) {
  return 4 * (t - 1 + std::exp(-t));
}

} // namespace

TEST_CASE("diffusion fit: not_diffusive flags a window still ballistic or still subdiffusive",
          "[diffusion_fit]") {
  // Reference: the exact curves' log slope over the window. Tolerance 0.05 (the default), lag
  // errors exact (slope_error = 0), so the flag is |slope - 1| > 0.05.
  SECTION("free Langevin disks, ballistic window [0.1, 1]: slope 1.9") {
    const DiffusionFit f = fit_diffusion(make_curves(langevin, 16));
    INFO("slope " << f.slope << ", D_window " << f.D_window);
    CHECK(f.t0 == Approx(0.1));
    CHECK(f.t1 == Approx(1));
    CHECK(f.slope > 1.8);
    CHECK(f.not_diffusive);
    CHECK(f.method == "window"); // no subdiffusive stretch
  }
  SECTION("free Langevin disks, window [2, 20]: slope 1.25 (the liquid scene's)") {
    DiffusionFitParams p;
    p.window_t0 = 2, p.window_t1 = 20;
    const DiffusionFit f = fit_diffusion(make_curves(langevin, 1000), p);
    INFO("slope " << f.slope);
    CHECK(f.slope > 1.1);
    CHECK(f.slope < 1.4);
    CHECK(f.not_diffusive);
  }
  SECTION("free Langevin disks, window [100, 1000]: diffusive, D exact") {
    const DiffusionFit f = fit_diffusion(make_curves(langevin, 16000));
    INFO("slope " << f.slope << ", D " << f.D);
    CHECK_FALSE(f.not_diffusive);
    CHECK(f.D == Approx(1).epsilon(1e-9)); // the free intercept takes up the -4 / gamma
  }
  SECTION("power laws t^(1 +- 0.04) pass, t^(1 +- 0.06) do not; tolerance 0.1 passes them") {
    for (double delta : {-0.06, -0.04, 0.04, 0.06}) {
      const DiffusionCurves c = make_curves([&](double t) { return std::pow(t, 1 + delta); }, 1e4);
      const DiffusionFit f = fit_diffusion(c);
      INFO("delta " << delta << ": slope " << f.slope << " +- " << f.slope_error);
      CHECK(f.slope == Approx(1 + delta).epsilon(1e-9));
      CHECK(f.not_diffusive == (std::abs(delta) > 0.05));
      DiffusionFitParams loose;
      loose.tolerance = 0.1;
      CHECK_FALSE(fit_diffusion(c, loose).not_diffusive);
    }
  }
  SECTION("the seed's shapes at 32 t_x: flagged, the window's D low (sharp) or high (additive)") {
    const DiffusionFit s = fit_diffusion(make_curves(sharp, 32));
    const DiffusionFit a = fit_diffusion(make_curves(additive, 32));
    INFO("sharp: slope " << s.slope << ", D_window / D " << 4 * s.D_window << "; additive: slope "
                         << a.slope << ", D_window / D " << 4 * a.D_window);
    CHECK(s.not_diffusive);
    CHECK(a.not_diffusive);
    CHECK(4 * s.D_window < 0.97);
    CHECK(4 * a.D_window > 1.03);
    // Not reported when not diffusive (the stretch exists: eta2 is there).
    CHECK(std::isfinite(s.subdiffusive.exponent));
    CHECK(std::isnan(s.t_cross));
    CHECK(std::isnan(a.t_cross));
    // At 4096 t_x the sharp shape is diffusive in the window: t_cross is reported, near t_x = 1
    // (A t^eta2 with eta2 from the stretch, biased by the crossover: within a factor 2).
    const DiffusionFit l = fit_diffusion(make_curves(sharp, 4096));
    CHECK_FALSE(l.not_diffusive);
    REQUIRE(std::isfinite(l.t_cross));
    CHECK(std::abs(std::log(l.t_cross)) < std::log(2.0));
  }
}

TEST_CASE("diffusion fit: the crossover fit recovers the form's parameters from exact curves",
          "[diffusion_fit]") {
  // Reference: the generating D = 1/4, t_x = 1, eta = 1/2, beta (2: sharp, 1/2: additive).
  // Tolerance 1e-6 relative: exact curves, the solver converges to 1e-10.
  for (double R : {16.0, 1024.0})
    for (int shape = 0; shape < 2; ++shape) {
      const double beta = shape == 0 ? 2 : 0.5;
      const DiffusionFit f = fit_diffusion(make_curves(shape == 0 ? sharp : additive, R));
      const CrossoverFit& x = f.crossover;
      INFO("R " << R << ", beta " << beta << ": D " << x.D << " t_x " << x.t_x << " eta " << x.eta
                << " beta " << x.beta << " over [" << x.t0 << ", " << x.t1 << "]");
      CHECK(x.D == Approx(0.25).epsilon(1e-6));
      CHECK(x.t_x == Approx(1).epsilon(1e-6));
      CHECK(x.eta == Approx(0.5).epsilon(1e-6));
      CHECK(x.beta == Approx(beta).epsilon(1e-6));
      CHECK(x.t1 == Approx(f.t1));
      CHECK(x.D_error < 1e-6 * x.D); // the blocks are the curve itself
      CHECK(f.method == "crossover");
      CHECK(f.D == x.D);
    }
}

TEST_CASE("diffusion fit: the crossover fit's block error is honest on noisy curves",
          "[diffusion_fit][honest]") {
  // The seed's sharp shape with its ballistic head, run 64 t_x, 1% noise (make_curves), 200
  // realizations. Reference: the true D = 1/4 and the exact curve's crossover D (its bias).
  // Tolerances: the rms of (D - D_exact) / D_error is 1.18 for a t distribution with K - 1 = 7
  // degrees of freedom; accepted 0.7 to 1.7. The mean D within 4 standard errors of the exact
  // curve's.
  const Shape f = with_head(sharp);
  const double exact = fit_diffusion(make_curves(f, 64)).crossover.D;
  std::vector<double> D, pulls;
  for (int r = 0; r < 200; ++r) {
    const DiffusionFit x = fit_diffusion(make_curves(f, 64, 0.01, 100 + r));
    if (!std::isfinite(x.crossover.D) || !(x.crossover.D_error > 0)) continue;
    D.push_back(x.crossover.D);
    pulls.push_back((x.crossover.D - exact) / x.crossover.D_error);
  }
  double ms = 0;
  for (double p : pulls)
    ms += p * p;
  const double rms = std::sqrt(ms / double(pulls.size()));
  const MeanError m = mean_error(D);
  std::printf("crossover D over %zu noisy curves: %.5f +- %.5f (exact curve %.5f); rms pull %.3f\n",
              D.size(), m.mean, m.error, exact, rms);
  INFO("fits " << D.size() << " of 200; D " << m.mean << " +- " << m.error << " (exact curve "
               << exact << ", true 0.25); pull rms " << rms);
  CHECK(D.size() >= 195);
  CHECK(rms > 0.7);
  CHECK(rms < 1.7);
  CHECK(std::abs(m.mean - exact) < 4 * m.error);
  CHECK(std::abs(exact / 0.25 - 1) < 0.03);
}

TEST_CASE("diffusion fit: bias of the window and crossover D against the run length", "[bias]") {
  // The README's table ("The D fit"). Reference: the true D of each exact shape (with its
  // ballistic head at 1e-3 t_x). The claim checked: the crossover fit reaches |bias| < 3% (and
  // stays there at every longer run) at a run at most an eighth of the window's.
  const std::vector<double> runs = {8, 16, 32, 64, 128, 256, 512, 1024, 2048, 4096, 8192, 16384};
  const std::pair<const char*, Shape> shapes[] = {
      {"sharp (beta = 2)", sharp}, {"additive", additive}, {"erf slope", erf_slope}};
  std::printf("D / D_true - 1 (%%): run R in t_x; window | crossover\n%-18s", "shape");
  for (double R : runs)
    std::printf(" %13g", R);
  std::printf(" | needed R (window, crossover)\n");
  for (const auto& [name, shape] : shapes) {
    std::printf("%-18s", name);
    double need_w = NAN, need_x = NAN;
    for (auto R = runs.rbegin(); R != runs.rend(); ++R) { // the shortest R from which on < 3%
      const DiffusionFit f = fit_diffusion(make_curves(with_head(shape), *R));
      if (std::abs(4 * f.D_window - 1) < 0.03 && (std::isnan(need_w) || need_w == R[-1]))
        need_w = *R;
      if (std::abs(4 * f.crossover.D - 1) < 0.03 && (std::isnan(need_x) || need_x == R[-1]))
        need_x = *R;
    }
    for (double R : runs) {
      const DiffusionFit f = fit_diffusion(make_curves(with_head(shape), R));
      std::printf(" %6.1f|%6.1f", 100 * (4 * f.D_window - 1), 100 * (4 * f.crossover.D - 1));
    }
    std::printf(" | %g, %g\n", need_w, need_x);
    INFO(name << ": window needs R = " << need_w << " t_x, crossover " << need_x);
    REQUIRE(std::isfinite(need_x));
    CHECK((std::isnan(need_w) || need_x <= need_w / 8));
  }
  // With 1% noise (make_curves): the mean and sd of D / D_true - 1 over 50 realizations.
  std::printf("\nwith 1%% noise, 50 realizations: mean +- sd of D / D_true - 1 (%%); window | "
              "crossover\n%-18s",
              "shape");
  const double noisy_runs[] = {16, 64, 256, 1024};
  for (double R : noisy_runs)
    std::printf(" %25g", R);
  std::printf("\n");
  for (const auto& [name, shape] : shapes) {
    std::printf("%-18s", name);
    for (double R : noisy_runs) {
      std::vector<double> w, x;
      for (int r = 0; r < 50; ++r) {
        const DiffusionFit f = fit_diffusion(make_curves(with_head(shape), R, 0.01, 1000 + r));
        w.push_back(100 * (4 * f.D_window - 1));
        if (std::isfinite(f.crossover.D)) x.push_back(100 * (4 * f.crossover.D - 1));
      }
      const auto sd = [](const std::vector<double>& v) {
        return mean_error(v).error * std::sqrt(double(v.size()));
      };
      std::printf(" %5.1f+-%4.1f|%5.1f+-%4.1f", mean_error(w).mean, sd(w), mean_error(x).mean,
                  sd(x));
      CHECK(x.size() == 50); // the crossover fit converges on every noisy curve
    }
    std::printf("\n");
  }
}

TEST_CASE("diffusion fit: the window and tolerance keys", "[diffusion_fit]") {
  const auto read = [](const std::string& text) {
    toml::table t = toml::parse(text);
    Reader in(t);
    return read_displacement(in, 100);
  };
  // Defaults: the automatic window, tolerance 0.05.
  const DisplacementParams d = read("");
  CHECK(std::isnan(d.fit.window_t0));
  CHECK(d.fit.tolerance == 0.05);
  const DisplacementParams p =
      read("[displacement]\nfit_window = [0.5, 40]\ndiffusive_tolerance = 0.1\n");
  CHECK(p.fit.window_t0 == 0.5);
  CHECK(p.fit.window_t1 == 40);
  CHECK(p.fit.tolerance == 0.1);
  // The window given: the lags within it (8 per decade: 0.562 to 31.6 of [0.5, 40]).
  const DiffusionFit f = fit_diffusion(make_curves(langevin, 1e4), p.fit);
  CHECK(f.t0 == Approx(std::pow(10.0, -2 / 8.0)));
  CHECK(f.t1 == Approx(std::pow(10.0, 12 / 8.0)));
  // Bad values name the key.
  for (const char* bad :
       {"fit_window = [2, 1]", "fit_window = [0, 1]", "fit_window = [1]", "fit_window = [1, 2, 3]",
        "diffusive_tolerance = 1.5", "diffusive_tolerance = -0.1"}) {
    INFO(bad);
    const std::string key = std::string(bad).substr(0, std::string(bad).find(' '));
    CHECK_THROWS_WITH(read(std::string("[displacement]\n") + bad + "\n"),
                      Catch::Contains("displacement." + key));
  }
}
