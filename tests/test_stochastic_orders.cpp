// Weak and strong orders of the steppers on linear Langevin problems with exact answers
// (tests/problems/harmonic_trap.hpp): free disks (Ornstein-Uhlenbeck velocities) and disks in a
// harmonic trap; m = 1, gamma = 1, Gamma = 4 (kT = Gamma / (4 m gamma) = 1), trap k = 1
// (omega = 1); Gaussian kicks unless stated. Each run has many independent disks (one column
// each, no pairs); statistical errors are standard errors over disks.
//
// How the weak errors are measured (control variate). Next to the stepper, every disk follows a
// control chain y_c' = E y_c + c u1: the exact transition of the continuum process over h
// (ExactTransition) driven only by u1, the stepper's own kick of the step normalised to N(0, 1),
// with the part of the exact increment that is independent of the kick (cx2 u2, the
// Levy-area-like term no scheme that sees only the kick can follow) left out. The control's
// stationary moments are exact, computable numbers (2x2 Lyapunov equation, below), within
// O(h^2) of the continuum. The weak error of an observable f is then
//   E f(stepper) - f_continuum = mean(f(stepper) - f(control))  +  (E f(control) - f_continuum),
// the first term estimated over disks with a variance that is O(h^3..h^4) instead of O(1)
// (both chains see the same kicks), the second exact. This is what makes O(h^2) errors of 1e-4
// measurable in a second. References per stepper, observable and step:
//  - the exact discrete value of the scheme (the stationary law of its linear map, written out
//    in tests/problems/steppers.hpp from the scheme's equations, independently of the stepper
//    code): |measured - exact
//    discrete| <= 4 sigma + 1e-9;
//  - the continuum value: the fitted slope of log|weak error| against log h must lie within 0.3
//    of the expected weak order; where theory says the error is exactly zero, |error| <= 4 sigma
//    + 1e-9 instead. Every nonzero error must exceed 10 sigma (statistics well below the effect).
#include "integrators/stepper.hpp"
#include "models/agitation.hpp"
#include "src/core/rng.hpp"
#include "tests/problems/harmonic_trap.hpp"
#include "tests/problems/steppers.hpp"

#include <catch2/catch.hpp>

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <string>
#include <vector>

using namespace granudiff;
using namespace granudiff::test;

namespace {

constexpr double kMass = 1.0, kGamma = 1.0, kNoise = 4.0;
constexpr double kT = kNoise / (4 * kMass * kGamma); // = 1
constexpr double kSpring = 1.0;
constexpr double kCorrelationTime = 2.0 / kGamma; // t of <v(0).v(t)>
const std::vector<double> kSteps = {0.05, 0.05 * M_SQRT2, 0.1, 0.1 * M_SQRT2, 0.2};
const std::vector<double> kFreeSteps = {0.05 * M_SQRT2, 0.1, 0.1 * M_SQRT2, 0.2}; // cheaper
// Every registered stepper; its linear map and expected orders are its row in
// tests/problems/steppers.hpp (linear_step, weak).
const std::vector<std::string>& steppers() {
  for (const auto& name : steppers_under_test())
    if (!traits(name).linear_step)
      FAIL("stepper " << name << " has no linear_step in tests/problems/steppers.hpp");
  return steppers_under_test();
}

// ---- exact discrete references: each scheme on the linear problem, per component -------------
// y = (x, v), one step y' = M y + N xi, xi = sqrt(Gamma h) R_c / m the velocity kick of the step
// (variance Gamma h / (2 m^2)), from each scheme's equations with F = -k x (the linear_step of
// its row in tests/problems/steppers.hpp).
struct LinearMap {
  Eigen::Matrix2d M;
  Eigen::Vector2d N;
};

LinearMap linear_map(const std::string& name, double h, double k) {
  const LinearProblem q{h, k, kMass, kGamma};
  const auto step = traits(name).linear_step;
  const auto ex = step(1, 0, 0, q), ev = step(0, 1, 0, q), en = step(0, 0, 1, q);
  LinearMap out;
  out.M << ex[0], ev[0], ex[1], ev[1];
  out.N << en[0], en[1];
  return out;
}

double kick_variance(double h) {
  return kNoise * h / (2 * kMass * kMass);
}

// Stationary covariance of y' = M y + n u, u ~ N(0, 1): C = M C M^T + n n^T (doubling).
Eigen::Matrix2d stationary_covariance(Eigen::Matrix2d M, const Eigen::Vector2d& n) {
  Eigen::Matrix2d C = n * n.transpose();
  for (int j = 0; j < 40; ++j) {
    C += M * C * M.transpose();
    M = M * M;
  }
  return C;
}

// Stationary moments of a linear chain y' = M y + n u, per component, for the observables
// measured: <x^2>, <v^2> (trap); <v^2>, <v(0) v(L h)>, D (free: the v block alone is stationary;
// the noise of one step moves x by n_x directly and by M01 n_v / (1 - rho) through v).
struct Moments {
  double x2 = 0, v2 = 0, corr = 0, diffusion = 0;
};
Moments chain_moments(const Eigen::Matrix2d& M, const Eigen::Vector2d& n, double k, long lag,
                      double h) {
  Moments out;
  if (k > 0) {
    const Eigen::Matrix2d C = stationary_covariance(M, n);
    out.x2 = C(0, 0);
    out.v2 = C(1, 1);
  } else {
    const double rho = M(1, 1);
    out.v2 = n(1) * n(1) / (1 - rho * rho);
    out.corr = std::pow(rho, static_cast<double>(lag)) * out.v2;
    const double shift = n(0) + M(0, 1) * n(1) / (1 - rho);
    out.diffusion = shift * shift / (2 * h);
  }
  return out;
}

// Continuum values, per component.
Moments continuum(double k, long lag, double h) {
  Moments out;
  out.x2 = k > 0 ? kT / k : 0.0;
  out.v2 = kT / kMass;
  out.corr = kT / kMass * std::exp(-kGamma * lag * h);
  out.diffusion = kT / (kMass * kGamma);
  return out;
}

// Weak errors in units of the continuum values (corr: of kT/m): (a - continuum) / scale.
Moments relative_error(const Moments& a, const Moments& exact) {
  Moments e;
  e.x2 = exact.x2 > 0 ? a.x2 / exact.x2 - 1 : 0.0;
  e.v2 = a.v2 / exact.v2 - 1;
  e.corr = (a.corr - exact.corr) / exact.v2;
  e.diffusion = a.diffusion / exact.diffusion - 1;
  return e;
}

Moments scheme_error(const std::string& name, double h, double k, long lag) {
  const LinearMap map = linear_map(name, h, k);
  return relative_error(chain_moments(map.M, map.N * std::sqrt(kick_variance(h)), k, lag, h),
                        continuum(k, lag, h));
}

// ---- statistics ---------------------------------------------------------------------------
struct Estimate {
  double mean = 0, error = 0; // mean over disks and its standard error
};
Estimate over_disks(const std::vector<double>& per_disk) {
  Estimate e;
  const double n = static_cast<double>(per_disk.size());
  for (double v : per_disk)
    e.mean += v / n;
  double var = 0;
  for (double v : per_disk)
    var += (v - e.mean) * (v - e.mean);
  e.error = std::sqrt(var / (n - 1) / n);
  return e;
}

// Least-squares slope of log|e| against log h.
double log_slope(const std::vector<double>& h, const std::vector<double>& e) {
  double mx = 0, my = 0;
  const double n = static_cast<double>(h.size());
  for (std::size_t j = 0; j < h.size(); ++j)
    mx += std::log(h[j]) / n, my += std::log(std::abs(e[j])) / n;
  double sxy = 0, sxx = 0;
  for (std::size_t j = 0; j < h.size(); ++j) {
    sxy += (std::log(h[j]) - mx) * (std::log(std::abs(e[j])) - my);
    sxx += (std::log(h[j]) - mx) * (std::log(h[j]) - mx);
  }
  return sxy / sxx;
}

std::array<double, 2> normals(const CounterRng& rng, std::uint64_t counter, std::uint32_t index) {
  const auto u = rng.uniform2(counter, index);
  const double r = std::sqrt(-2 * std::log(u[0]));
  return {r * std::cos(2 * M_PI * u[1]), r * std::sin(2 * M_PI * u[1])};
}

std::unique_ptr<Stepper> stepper_for(const std::string& name, double h) {
  StepperOptions o;
  o.stepper = stepper_kind(name);
  o.dt = h;
  return make_stepper(o);
}

Agitation agitation(std::uint64_t seed, Noise noise, int path_levels = 0) {
  Agitation a{kGamma, kNoise, seed, noise};
  a.path_levels = path_levels;
  return a;
}

// Both components of every disk drawn from the continuum stationary law (x = 0 if k = 0).
State stationary_start(int disks, double k, std::uint64_t seed) {
  const CounterRng rng(seed, Stream::placement);
  State s = origin_state(disks);
  const double sx = k > 0 ? std::sqrt(kT / k) : 0.0, sv = std::sqrt(kT / kMass);
  for (int i = 0; i < disks; ++i) {
    const auto gx = normals(rng, 0, i), gv = normals(rng, 1, i);
    s.position.col(i) << sx * gx[0], sx * gx[1];
    s.velocity.col(i) << sv * gv[0], sv * gv[1];
  }
  return s;
}

// ---- the coupled run ----------------------------------------------------------------------
struct Measured {
  Estimate x2, v2, corr, diffusion; // weak errors, relative as in relative_error()
  long lag = 0;                     // of the correlation, in steps
};

// Runs `disks` disks for t_burn + t_avg. Trap (k > 0): <x^2>, <v^2> averaged over t_avg.
// Free (k = 0): <v^2>, <v(0) v(t)> at t = lag h ~ 2 / gamma (every step a time origin), and D from
// the MSD growth between lags 6 / gamma and t_avg from the end of the burn-in (the transients
// e^{-gamma t} of stepper and control then shift D by < 1e-3 of its measured error).
Measured coupled_run(const std::string& name, double h, double k, int disks, double t_burn,
                     double t_avg, std::uint64_t seed) {
  HarmonicTrap model(disks, kMass, k, agitation(seed, Noise::gaussian));
  const Agitation& ag = *model.agitation();
  const ExactTransition exact(k, kMass, kGamma, kNoise, h);
  const Eigen::Vector2d c(exact.cx1, exact.cv);

  State s = stationary_start(disks, k, seed + 1);
  Eigen::Array2Xd xc = s.position, vc = s.velocity; // the control chain
  auto stepper = stepper_for(name, h);

  const long n_burn = std::lround(t_burn / h), n_avg = std::lround(t_avg / h);
  const long lag = std::lround(kCorrelationTime / h);
  const long msd_1 = std::lround(6.0 / (kGamma * h)), msd_2 = n_avg; // transients ~e^{-6}
  std::vector<double> dx2(disks, 0.0), dv2(disks, 0.0), dcorr(disks, 0.0), d1(disks), d2(disks);
  // The last `lag` velocities of both chains (ring buffers): every step is a time origin.
  std::vector<Eigen::Array2Xd> past(lag), past_c(lag);
  Eigen::Array2Xd x0, x0c;
  long products = 0;
  for (long n = 0; n < n_burn + n_avg; ++n) {
    for (int i = 0; i < disks; ++i) {
      const auto r = ag.unit_kick(s.step, i); // the kick the stepper is about to use
      for (int d = 0; d < 2; ++d) {
        const double u1 = M_SQRT2 * r[d]; // Gaussian components have variance 1/2
        const double x = xc(d, i), v = vc(d, i);
        xc(d, i) = exact.E(0, 0) * x + exact.E(0, 1) * v + c(0) * u1;
        vc(d, i) = exact.E(1, 0) * x + exact.E(1, 1) * v + c(1) * u1;
      }
    }
    stepper->step(s, model);
    const long since = n + 1 - n_burn; // steps into the averaging window
    if (since < 0) continue;
    if (since == 0) x0 = s.position, x0c = xc;
    const double* x = s.position.data();
    const double* v = s.velocity.data();
    if (since > 0)
      for (int j = 0; j < 2 * disks; ++j) {
        dx2[j / 2] += x[j] * x[j] - xc.data()[j] * xc.data()[j];
        dv2[j / 2] += v[j] * v[j] - vc.data()[j] * vc.data()[j];
      }
    Eigen::Array2Xd& slot = past[since % lag];
    Eigen::Array2Xd& slot_c = past_c[since % lag];
    if (since >= lag) { // slot holds the velocities of step since - lag
      for (int j = 0; j < 2 * disks; ++j)
        dcorr[j / 2] += v[j] * slot.data()[j] - vc.data()[j] * slot_c.data()[j];
      ++products;
    }
    slot = s.velocity;
    slot_c = vc;
    if (since == msd_1 || since == msd_2) {
      auto& out = since == msd_1 ? d1 : d2;
      for (int i = 0; i < disks; ++i)
        out[i] = (s.position.col(i) - x0.col(i)).square().sum() -
                 (xc.col(i) - x0c.col(i)).square().sum();
    }
  }

  // Per disk: stepper minus control, per component; then add the control's exact offset.
  const Moments ctrl = chain_moments(exact.E, c, k, lag, h), cont = continuum(k, lag, h);
  const Moments offset = relative_error(ctrl, cont);
  std::vector<double> ex2(disks), ev2(disks), ecorr(disks), ed(disks);
  for (int i = 0; i < disks; ++i) {
    ex2[i] = k > 0 ? dx2[i] / (2.0 * n_avg) / cont.x2 + offset.x2 : 0.0;
    ev2[i] = dv2[i] / (2.0 * n_avg) / cont.v2 + offset.v2;
    ecorr[i] = dcorr[i] / (2.0 * products) / cont.v2 + offset.corr;
    ed[i] = (d2[i] - d1[i]) / 2.0 / (2.0 * (msd_2 - msd_1) * h) / cont.diffusion + offset.diffusion;
  }
  Measured m;
  m.x2 = over_disks(ex2);
  m.v2 = over_disks(ev2);
  m.corr = over_disks(ecorr);
  m.diffusion = over_disks(ed);
  m.lag = lag;
  return m;
}

// Checks one observable of one stepper over the grid of steps: agreement with the exact
// discrete value at every h, then the order against the continuum.
// order kWeakUnresolved (a traits row, with its reason): the continuum error is below these
// statistics, so only the exact discrete value is checked.
void check_order(const std::string& what, int order, const std::vector<double>& steps,
                 const std::vector<Estimate>& measured, const std::vector<double>& discrete,
                 const char* unresolved = "") {
  std::vector<double> errors;
  for (std::size_t j = 0; j < steps.size(); ++j) {
    const Estimate& e = measured[j];
    INFO(what << " at h = " << steps[j] << ": measured " << e.mean << " +- " << e.error
              << ", exact discrete " << discrete[j]);
    CHECK(std::abs(e.mean - discrete[j]) <= 4 * e.error + 1e-9);
    if (order == 0) {
      CHECK(std::abs(discrete[j]) < 1e-9); // the linear map agrees that it is exact
      CHECK(std::abs(e.mean) <= 4 * e.error + 1e-9);
    } else if (order > 0) {
      CHECK(std::abs(e.mean) > 10 * e.error); // statistics well below the effect
    }
    errors.push_back(e.mean);
  }
  if (order > 0) {
    const double slope = log_slope(steps, errors);
    std::printf("    %-22s slope %.3f (expected %d)\n", what.c_str(), slope, order);
    INFO(what << ": fitted weak order " << slope << ", expected " << order);
    CHECK(std::abs(slope - order) <= 0.3);
  } else if (order == 0) {
    std::printf("    %-22s exact: |error| <= %.1e (4 sigma at h = 0.2: %.1e)\n", what.c_str(),
                std::abs(errors.back()), 4 * measured.back().error);
  } else {
    std::printf("    %-22s order not fitted: %s\n", what.c_str(), unresolved);
  }
}

void print_row(const char* what, double h, const Estimate& e, double discrete) {
  std::printf("  %-6s h %.4f  %+.6e +- %.1e   exact discrete %+.6e\n", what, h, e.mean, e.error,
              discrete);
}

} // namespace

TEST_CASE("Free disk (Ornstein-Uhlenbeck): weak errors of <v^2> and <v(0).v(t)> and D against "
          "the exact OU values and the exact discrete values per scheme - slopes within 0.3 of the "
          "weak order",
          "[stochastic][weak]") {
  constexpr int kDisks = 1500;
  for (const auto& name : steppers()) {
    const WeakOrders o = traits(name).weak;
    std::vector<Estimate> v2, corr, diffusion;
    std::vector<double> v2_d, corr_d, diffusion_d;
    std::printf("free disk, %s\n", name.c_str());
    for (double h : kFreeSteps) {
      const Measured m = coupled_run(name, h, 0.0, kDisks, 4.0, 16.0, 11);
      const Moments d = scheme_error(name, h, 0.0, m.lag);
      v2.push_back(m.v2), corr.push_back(m.corr), diffusion.push_back(m.diffusion);
      v2_d.push_back(d.v2), corr_d.push_back(d.corr), diffusion_d.push_back(d.diffusion);
      print_row("v2", h, m.v2, d.v2);
      print_row("corr", h, m.corr, d.corr);
      print_row("D", h, m.diffusion, d.diffusion);
    }
    check_order(name + " <v^2>", o.v2, kFreeSteps, v2, v2_d, o.unresolved);
    check_order(name + " <v(0).v(2/gamma)>", o.corr, kFreeSteps, corr, corr_d, o.unresolved);
    check_order(name + " D", o.diffusion, kFreeSteps, diffusion, diffusion_d, o.unresolved);
  }
}

TEST_CASE("Harmonic trap: weak errors of <x^2> and <v^2> against kT/k and kT/m and the exact "
          "discrete values per scheme - slopes within 0.3 of the weak order - zero where theory "
          "says exact",
          "[stochastic][weak]") {
  constexpr int kDisks = 300;
  for (const auto& name : steppers()) {
    const WeakOrders o = traits(name).weak;
    std::vector<Estimate> x2, v2;
    std::vector<double> x2_d, v2_d;
    std::printf("harmonic trap, %s\n", name.c_str());
    for (double h : kSteps) {
      const Measured m = coupled_run(name, h, kSpring, kDisks, 8.0, 24.0, 12);
      const Moments d = scheme_error(name, h, kSpring, 1);
      x2.push_back(m.x2), v2.push_back(m.v2);
      x2_d.push_back(d.x2), v2_d.push_back(d.v2);
      print_row("x2", h, m.x2, d.x2);
      print_row("v2", h, m.v2, d.v2);
    }
    check_order(name + " trap <x^2>", o.x2_trap, kSteps, x2, x2_d, o.unresolved);
    check_order(name + " trap <v^2>", o.v2_trap, kSteps, v2, v2_d, o.unresolved);
  }
}

TEST_CASE("Strong order on a shared Brownian path (Agitation::path_levels): E|y_h(T) - y_ref(T)| "
          "against a 16x finer Heun reference on the same path - slope within 0.3 of 1",
          "[stochastic][strong]") {
  // Harmonic trap, T = 2, h = 0.2 / 2^j (j = 0..4) with path_levels = 8 - j, reference
  // h = 0.2 / 2^8 with path_levels = 0: every run sees the same level-0 Gaussian increments.
  constexpr int kDisks = 128, kLevels = 8, kCoarse = 5;
  constexpr double kTime = 2.0, kStep0 = 0.2;
  const State start = stationary_start(kDisks, kSpring, 31);
  auto run = [&](const std::string& name, int j) {
    const double h = kStep0 / std::ldexp(1.0, j);
    HarmonicTrap model(kDisks, kMass, kSpring, agitation(32, Noise::gaussian, kLevels - j));
    State s = start;
    auto stepper = stepper_for(name, h);
    const long steps = std::lround(kTime / h);
    for (long n = 0; n < steps; ++n)
      stepper->step(s, model);
    REQUIRE(s.time == Approx(kTime).epsilon(1e-12));
    return s;
  };
  const State ref = run("heun", kLevels);
  for (const auto& name : steppers()) {
    std::vector<double> hs, ex, ev;
    for (int j = 0; j < kCoarse; ++j) {
      const State s = run(name, j);
      hs.push_back(kStep0 / std::ldexp(1.0, j));
      ex.push_back((s.position - ref.position).matrix().colwise().norm().mean());
      ev.push_back((s.velocity - ref.velocity).matrix().colwise().norm().mean());
    }
    const double sx = log_slope(hs, ex), sv = log_slope(hs, ev);
    std::printf("strong %-6s E|dx| %.2e .. %.2e slope %.3f   E|dv| %.2e .. %.2e slope %.3f\n",
                name.c_str(), ex.front(), ex.back(), sx, ev.front(), ev.back(), sv);
    INFO(name << ": strong order from positions " << sx << ", from velocities " << sv);
    CHECK(std::abs(sx - 1) <= 0.3);
    CHECK(std::abs(sv - 1) <= 0.3);
  }
}

TEST_CASE("Uniform kicks: the stationary <|v|^4>/<|v|^2>^2 of a free disk is 2 - 0.6 (1 - rho^2) / "
          "(1 + rho^2) with rho the scheme's one-step decay - the bias shrinks like dt - Gaussian "
          "kicks give 2",
          "[stochastic][uniform]") {
  // Per component v = sum_k w_k R_k with w_k ~ rho^k and uniform R (excess kurtosis -6/5): the
  // excess kurtosis is -1.2 sum w^4 / (sum w^2)^2 = -1.2 (1 - rho^2) / (1 + rho^2); in 2D, with
  // independent components, <|v|^4> / <|v|^2>^2 = 2 + (excess kurtosis) / 2.
  constexpr int kDisks = 1500;
  const std::vector<double> steps = {0.1, 0.2, 0.4, 0.8};
  auto ratio = [&](const std::string& name, double h, Noise noise) {
    HarmonicTrap model(kDisks, kMass, 0.0, agitation(41, noise));
    State s = stationary_start(kDisks, 0.0, 42);
    auto stepper = stepper_for(name, h);
    const long n_burn = std::lround(4.0 / h), n_avg = std::lround(40.0 / h);
    std::vector<double> a(kDisks, 0.0), b(kDisks, 0.0); // per disk <|v|^2>, <|v|^4>
    for (long n = 0; n < n_burn + n_avg; ++n) {
      stepper->step(s, model);
      if (n < n_burn) continue;
      for (int i = 0; i < kDisks; ++i) {
        const double v2 = s.velocity.col(i).square().sum();
        a[i] += v2 / n_avg;
        b[i] += v2 * v2 / n_avg;
      }
    }
    const double A = over_disks(a).mean, B = over_disks(b).mean, R = B / (A * A);
    std::vector<double> influence(kDisks); // delta method for the ratio
    for (int i = 0; i < kDisks; ++i)
      influence[i] = b[i] / (A * A) - 2 * B * a[i] / (A * A * A);
    return Estimate{R, over_disks(influence).error};
  };
  for (const auto& name : steppers()) {
    std::vector<double> bias;
    for (double h : steps) {
      const double rho = linear_map(name, h, 0.0).M(1, 1);
      const double expected = 2 - 0.6 * (1 - rho * rho) / (1 + rho * rho);
      const Estimate r = ratio(name, h, Noise::uniform);
      std::printf("uniform %-6s h %.2f  ratio %.4f +- %.4f  expected %.4f\n", name.c_str(), h,
                  r.mean, r.error, expected);
      INFO(name << " h = " << h << ": ratio " << r.mean << " +- " << r.error << ", expected "
                << expected);
      CHECK(std::abs(r.mean - expected) <= 4 * r.error);
      CHECK(2 - r.mean > 10 * r.error); // a resolved, negative bias
      bias.push_back(r.mean - 2);
    }
    for (std::size_t j = 1; j < bias.size(); ++j)
      CHECK(std::abs(bias[j - 1]) < std::abs(bias[j]));
    const double slope = log_slope(steps, bias);
    INFO(name << ": |bias| ~ h^" << slope);
    CHECK(std::abs(slope - 1) <= 0.3);
    const Estimate g = ratio(name, steps.back(), Noise::gaussian);
    INFO(name << " Gaussian kicks at h = " << steps.back() << ": ratio " << g.mean << " +- "
              << g.error);
    CHECK(std::abs(g.mean - 2) <= 4 * g.error);
  }
}
