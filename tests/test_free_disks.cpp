// Free disks under background damping and random kicks: the discrete noise convention of
// models/agitation.hpp, checked through the steppers.
//
// Every disk gets the impulse sqrt(Gamma dt) R per step, each component of R of variance 1/2
// (uniform on [-sqrt(3/2), sqrt(3/2)], or N(0, 1/2)). With F = 0 every stepper is then a linear
// one-step map per velocity component, v' = rho v + s sqrt(Gamma dt) R_c / m, its row in
// tests/problems/steppers.hpp (decay rho, kick_scale s, derived there from each scheme): an
// AR(1) process with the exact stationary variance (both components)
//   <v^2> = s^2 Gamma dt / (m^2 (1 - rho^2)).
// In closed form: verlet Gamma dt / (m^2 (1 - exp(-2 gamma dt))) (apply_agitation,
// Agitation::free_v2); euler Gamma / (gamma m^2 (2 - gamma dt)); heun
// (Gamma / (2 gamma m^2)) (2 - gamma dt) / (2 - gamma dt + (gamma dt)^2 / 2); baoab and gjf the
// continuum Gamma / (2 gamma m^2) at every dt. At gamma dt = 0.5 (used here) these are 1.582,
// 1.333, 0.923, 1 and 1 times the continuum, and the seed's printed 2 Gamma convention would
// give 2: pairwise 7.7% apart or more, over 50 standard errors, so each scheme is pinned. The
// one-step decays rho (exp(-0.5) = 0.6065, 1 - 0.5, 0.625, 0.6065, 0.6) are resolved by the
// lag-1 residual to >= 10 standard errors as well. All statistical tests are within 3 standard
// errors; each disk is an independent process (the disks never touch, which the run checks), so
// the standard errors come from the spread of per-disk time averages across disks, which needs
// no model of the time correlation. A stepper whose free-disk map is not known (its row says
// why) skips only the checks that need it, with a warning.
#include "models/agitation.hpp"
#include "src/core/rng.hpp"
#include "src/run/run_scene.hpp"
#include "src/scene/scene.hpp"
#include "tests/problems/steppers.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

using namespace granudiff;
using granudiff::test::TestedStepper;
using granudiff::test::traits;

namespace {

// Disks on a square lattice of spacing 20 in a periodic box: the run's rms displacement is
// about 2.5, so they never touch (checked). Contacts would be elastic anyway (mu = gamma_n = 0).
struct FreeDisks {
  int side = 32; // side^2 disks
  double spacing = 20;
  double gamma = 2, Gamma = 0.04, dt = 0.25, mass = 1; // gamma dt = 0.5, <v^2> about 0.01
  std::uint64_t seed = 20261213;
  std::string noise = "uniform", stepper = "verlet";

  int n() const { return side * side; }
  Scene scene() const {
    std::ostringstream t;
    t.precision(17);
    t << "[system]\nn = " << n() << "\nmass = " << mass << "\nbox = [" << side * spacing << ", "
      << side * spacing << "]\nperiodic = true\n"
      << "[contact]\nmu = 0.0\ngamma_n = 0.0\n"
      << "[agitation]\ngamma = " << gamma << "\nGamma = " << Gamma << "\nnoise = \"" << noise
      << "\"\n[initial]\nposition = [";
    for (int k = 0; k < n(); ++k)
      t << (k ? ", " : "") << "[" << (k % side + 0.5) * spacing << ", "
        << (k / side + 0.5) * spacing << "]";
    t << "]\n[integrator]\nstepper = \"" << stepper << "\"\ndt = " << dt
      << "\n[run]\nsteps = 0\nseed = " << seed << "\n";
    return parse_scene(t.str(), {}, "free-disk test");
  }
  double gh() const { return gamma * dt; }
  // Exact stationary <v^2> of the stepper's discrete scheme (both components).
  double exact_v2(const TestedStepper& tr) const { return tr.free_v2(Gamma, gamma, mass, dt); }
  double continuum_v2() const { return Gamma / (2 * gamma * mass * mass); }
};

struct MeanSe {
  double mean, se;
};
// Mean over disks and its standard error (the disks are independent).
MeanSe over_disks(const Eigen::ArrayXd& x) {
  const double mean = x.mean();
  const double var = (x - mean).square().sum() / (x.size() - 1);
  return {mean, std::sqrt(var / x.size())};
}

// Per-disk time averages over `samples` steps after `burn_in` steps from rest.
struct Averages {
  Eigen::ArrayXd vx, vy, vx2, vy2, vxvy;
  Eigen::ArrayXd lag_residual; // v(s) . (v(s+1) - rho v(s)): mean 0 for the scheme's decay rho
  long contacts = 0;           // touching pairs summed over all steps (must be 0)
};

Averages run_free(const FreeDisks& fd, double decay, int burn_in, int samples) {
  Simulation sim = build_simulation(fd.scene());
  const int n = sim.state.size();
  Averages a;
  a.vx = a.vy = a.vx2 = a.vy2 = a.vxvy = a.lag_residual = Eigen::ArrayXd::Zero(n);
  Forces probe;
  Eigen::Array2Xd previous;
  for (int s = 0; s < burn_in + samples; ++s) {
    sim.stepper->step(sim.state, *sim.model);
    sim.model->evaluate(sim.state, 0.0, probe);
    a.contacts += probe.contacts;
    const auto& v = sim.state.velocity;
    if (s >= burn_in) {
      a.vx += v.row(0).transpose();
      a.vy += v.row(1).transpose();
      a.vx2 += v.row(0).square().transpose();
      a.vy2 += v.row(1).square().transpose();
      a.vxvy += (v.row(0) * v.row(1)).transpose();
      if (s > burn_in)
        a.lag_residual += (previous * (v - decay * previous)).colwise().sum().transpose();
    }
    previous = v;
  }
  for (auto* x : {&a.vx, &a.vy, &a.vx2, &a.vy2, &a.vxvy})
    *x /= samples;
  a.lag_residual /= samples - 1;
  return a;
}

// The known one-step decays and stationary <v^2> of all rows, for the "pins the scheme" checks.
std::vector<double> other_values(const std::string& stepper, double own,
                                 double (*value)(const TestedStepper&)) {
  std::vector<double> out;
  for (const auto& row : granudiff::test::stepper_traits_table())
    if (row.name != stepper && row.free_disk_known()) {
      const double v = value(row);
      if (std::abs(v - own) > 1e-9 * std::abs(own)) out.push_back(v);
    }
  return out;
}

} // namespace

// Reference: the closed forms of the steppers' documentation (header above), written out
// independently of the table's (rho, s), which must reproduce them to 1e-12 at every gamma dt;
// baoab and gjf equal the continuum exactly; Agitation::free_v2 (the defining AR(1) of
// apply_agitation, verlet's scheme) equals verlet's value. Every registered stepper has a row.
TEST_CASE("free disks: each stepper's one-step map gives its documented closed-form stationary "
          "<v^2> (1e-12)",
          "[agitation][free][formula]") {
  const double Gamma = 0.04, gamma = 2, m = 1.5;
  for (const auto& stepper : granudiff::test::steppers_under_test()) {
    const TestedStepper& tr = traits(stepper);
    DYNAMIC_SECTION(stepper) {
      if (!tr.free_disk_known()) {
        WARN(stepper << ": free-disk map unknown (" << tr.free_disk_unknown
                     << "): closed-form check skipped");
        continue;
      }
      for (const double h : {1e-3, 0.05, 0.25, 0.6}) {
        const double g = gamma * h, continuum = Gamma / (2 * gamma * m * m);
        double closed = NAN;
        switch (stepper_kind(stepper)) {
        case StepperKind::verlet:
        case StepperKind::arkode: // lie: verlet's AR(1) to the table's accuracy in exp(-gamma h)
          closed = Gamma * h / (m * m * (1 - std::exp(-2 * g)));
          break;
        case StepperKind::euler:
          closed = Gamma / (gamma * m * m * (2 - g));
          break;
        case StepperKind::heun:
          closed = continuum * (2 - g) / (2 - g + g * g / 2);
          break;
        case StepperKind::baoab:
        case StepperKind::gjf:
          closed = continuum;
          break;
        }
        CAPTURE(h, closed, tr.free_v2(Gamma, gamma, m, h));
        if (std::isnan(closed)) {
          FAIL("no documented closed form for stepper " << stepper << " in this test");
        }
        CHECK(tr.free_v2(Gamma, gamma, m, h) == Approx(closed).epsilon(1e-12));
        if (stepper == "verlet") {
          const Agitation ag{gamma, Gamma, 1};
          CHECK(ag.free_v2(m, h) == Approx(closed).epsilon(1e-12));
        }
      }
    }
  }
}

// Reference: each stepper's exact discrete stationary <v^2> (its row), 3 standard errors, with
// every other scheme's value, the continuum (where it differs) and the seed's 2 Gamma value
// beyond 10 standard errors. Also zero mean, isotropy, no x-y correlation, and the scheme's
// one-step decay rho (lag-1 residual, a martingale increment of mean 0) within 3 SE, every other
// scheme's decay beyond 10 SE.
TEST_CASE("free disks: stationary <v^2> is each scheme's exact discrete value at gamma dt = 0.5 "
          "(3 SE)",
          "[agitation][free]") {
  for (const auto& stepper : granudiff::test::steppers_under_test())
    for (const std::string noise : {"uniform", "gaussian"}) {
      const TestedStepper& tr = traits(stepper);
      DYNAMIC_SECTION(stepper << " with " << noise << " noise") {
        FreeDisks fd;
        fd.stepper = stepper;
        fd.noise = noise;
        const bool known = tr.free_disk_known();
        if (!known)
          WARN(stepper << ": free-disk map unknown (" << tr.free_disk_unknown
                       << "): <v^2> and lag-1 decay checks skipped");
        const double decay = known ? tr.decay(fd.gh()) : std::exp(-fd.gh());
        // Burn-in 50 steps: the memory of v = 0 decays as rho^100 < 1e-20.
        const Averages a = run_free(fd, decay, 50, 1500);
        REQUIRE(a.contacts == 0);

        const MeanSe v2 = over_disks(a.vx2 + a.vy2);
        if (known) {
          const double exact = fd.exact_v2(tr), continuum = fd.continuum_v2();
          CAPTURE(v2.mean, v2.se, exact, continuum, (v2.mean - exact) / v2.se);
          CHECK(std::abs(v2.mean - exact) < 3 * v2.se);
          std::vector<double> others = other_values(
              stepper, exact, [](const TestedStepper& r) { return FreeDisks{}.exact_v2(r); });
          others.push_back(2 * continuum); // the seed's printed 2 Gamma
          if (std::abs(exact / continuum - 1) > 1e-9) others.push_back(continuum);
          for (const double other : others) {
            CAPTURE(other, (v2.mean - other) / v2.se);
            CHECK(std::abs(v2.mean - other) > 10 * v2.se); // pins the scheme
          }
        }

        for (const Eigen::ArrayXd* mean : {&a.vx, &a.vy}) {
          const MeanSe m = over_disks(*mean);
          CAPTURE(m.mean, m.se, m.mean / m.se);
          CHECK(std::abs(m.mean) < 3 * m.se);
        }
        const MeanSe aniso = over_disks(a.vx2 - a.vy2);
        CAPTURE(aniso.mean, aniso.se, aniso.mean / aniso.se);
        CHECK(std::abs(aniso.mean) < 3 * aniso.se);
        const MeanSe xy = over_disks(a.vxvy);
        CAPTURE(xy.mean, xy.se, xy.mean / xy.se);
        CHECK(std::abs(xy.mean) < 3 * xy.se);

        // Lag 1: <v(s) . v(s+1)> = rho <v^2>. Another decay rho' would leave a residual of
        // (rho - rho') <v^2>.
        if (known) {
          const MeanSe lag = over_disks(a.lag_residual);
          CAPTURE(decay, lag.mean, lag.se, lag.mean / lag.se);
          CHECK(std::abs(lag.mean) < 3 * lag.se);
          for (const double other : other_values(stepper, decay, [](const TestedStepper& r) {
                 return r.decay(FreeDisks{}.gh());
               })) {
            const double residual = (decay - other) * v2.mean;
            CAPTURE(other, residual / lag.se);
            CHECK(std::abs(residual) > 10 * lag.se); // the test resolves the scheme's decay
          }
        }
      }
    }
}

// Reference: <v^2> scales as 1/m^2 (the impulse sqrt(Gamma dt) R is shared by a mass m) in every
// scheme: the m = 2 velocities are exactly half the m = 1 ones, step by step (1e-12 relative;
// any linear scheme divides the kick by m), and the m = 2 <v^2> is the exact discrete value
// within 3 SE, with the 1/m scaling (twice the value) beyond 10 SE.
TEST_CASE("free disks: mass 2 gives a quarter of the m = 1 stationary <v^2> (3 SE) and half the "
          "velocities (1e-12)",
          "[agitation][free]") {
  for (const auto& stepper : granudiff::test::steppers_under_test()) {
    const TestedStepper& tr = traits(stepper);
    DYNAMIC_SECTION(stepper) {
      FreeDisks fd;
      fd.stepper = stepper;
      fd.side = 10;
      FreeDisks heavy = fd;
      heavy.mass = 2;
      Simulation light_sim = build_simulation(fd.scene()),
                 heavy_sim = build_simulation(heavy.scene());
      double worst = 0;
      for (int s = 0; s < 30; ++s) {
        light_sim.stepper->step(light_sim.state, *light_sim.model);
        heavy_sim.stepper->step(heavy_sim.state, *heavy_sim.model);
        const Eigen::Array2Xd& vl = light_sim.state.velocity;
        worst = std::max(worst, (2 * heavy_sim.state.velocity - vl).abs().maxCoeff() /
                                    vl.abs().maxCoeff());
      }
      CAPTURE(worst);
      CHECK(worst < 1e-12);

      if (!tr.free_disk_known()) {
        WARN(stepper << ": free-disk map unknown (" << tr.free_disk_unknown
                     << "): <v^2> check skipped");
        continue;
      }
      heavy.side = 32;
      const Averages a = run_free(heavy, tr.decay(heavy.gh()), 50, 800);
      REQUIRE(a.contacts == 0);
      const MeanSe v2 = over_disks(a.vx2 + a.vy2);
      const double exact = heavy.exact_v2(tr), unit_mass = fd.exact_v2(tr);
      CAPTURE(v2.mean, v2.se, exact, (v2.mean - exact) / v2.se);
      REQUIRE(exact == Approx(unit_mass / 4).epsilon(1e-14));
      CHECK(std::abs(v2.mean - exact) < 3 * v2.se);
      CHECK(std::abs(v2.mean - unit_mass / 2) > 10 * v2.se);
    }
  }
}

// Kick statistics of n samples x: largest |x|, and the kurtosis <x^4> / <x^2>^2 with its
// delta-method standard error
// Var(k) = [Var(x^4) - 2 k Cov(x^4, x^2) <x^2> + k^2 <x^2>^2 Var(x^2)] / (n <x^2>^4).
struct KickStats {
  double largest = 0, m2 = 0, m4 = 0, m6 = 0, m8 = 0;
  long count = 0;
  void add(double x) {
    largest = std::max(largest, std::abs(x));
    const double x2 = x * x;
    m2 += x2, m4 += x2 * x2, m6 += x2 * x2 * x2, m8 += x2 * x2 * x2 * x2;
    ++count;
  }
  // Checks the bound |x| <= bound (approached to 1%) for uniform noise, and the kurtosis 9/5
  // (uniform) or 3 (Gaussian) within 3 SE. The triangular law (sum of two uniforms, kurtosis
  // 2.4) would be 40 SE away.
  void check(const std::string& noise, double bound) const {
    const double a2 = m2 / count, a4 = m4 / count, a6 = m6 / count, a8 = m8 / count;
    const double k = a4 / (a2 * a2);
    const double var_k =
        ((a8 - a4 * a4) - 2 * k * (a6 - a4 * a2) * a2 + k * k * a2 * a2 * (a4 - a2 * a2)) /
        (count * std::pow(a2, 4));
    const double se = std::sqrt(var_k), expected = noise == "uniform" ? 1.8 : 3.0;
    CAPTURE(largest / bound, k, se, (k - expected) / se);
    if (noise == "uniform") {
      CHECK(largest <= bound);
      CHECK(largest > 0.99 * bound);
    }
    CHECK(std::abs(k - expected) < 3 * se);
  }
};

// Reference: apply_agitation on v = 0 leaves each component equal to a single kick
// sqrt(Gamma dt) R_x / m, so |v_x| <= sqrt(Gamma dt) sqrt(3/2) / m, kurtosis 9/5 (uniform) or 3
// (Gaussian) (KickStats::check), 40960 samples. Through a stepper, one step from v = 0 of a free
// disk is the pure kick kick_scale(gamma dt) sqrt(Gamma dt) R / m (its row: 1 for verlet and
// euler, 1 - gamma dt/2 for heun, the OU factor c for baoab, 1/(1 + gamma dt/2) for gjf), with R
// the step's unit kick Agitation::unit_kick(step, disk): checked exactly (1e-12 relative), then
// the same bound with that scale and the same kurtosis.
TEST_CASE("free disks: one-step kicks from rest are bounded by kick_scale sqrt(Gamma dt) "
          "sqrt(3/2) / m with kurtosis 9/5",
          "[agitation][free]") {
  for (const double mass : {1.0, 2.0})
    for (const std::string noise : {"uniform", "gaussian"}) {
      DYNAMIC_SECTION("apply_agitation with m = " << mass << " and " << noise << " noise") {
        const Agitation ag{2.0, 0.04, 20261213,
                           noise == "uniform" ? Noise::uniform : Noise::gaussian};
        const double dt = 0.25;
        const Particles p = Particles::binary(1024, 0.5, 0.5, mass);
        KickStats stats;
        for (int s = 0; s < 20; ++s) {
          Eigen::Array2Xd v = Eigen::Array2Xd::Zero(2, 1024);
          apply_agitation(ag, p, s, dt, v);
          for (const double x : v.reshaped())
            stats.add(x);
        }
        stats.check(noise, std::sqrt(ag.Gamma * dt) * std::sqrt(1.5) / mass);
      }
    }
  for (const auto& stepper : granudiff::test::steppers_under_test()) {
    const TestedStepper& tr = traits(stepper);
    for (const double mass : {1.0, 2.0})
      for (const std::string noise : {"uniform", "gaussian"}) {
        DYNAMIC_SECTION(stepper << " with m = " << mass << " and " << noise << " noise") {
          if (!tr.free_disk_known()) {
            WARN(stepper << ": free-disk map unknown (" << tr.free_disk_unknown
                         << "): one-step kick checks skipped");
            continue;
          }
          FreeDisks fd;
          fd.stepper = stepper;
          fd.mass = mass;
          fd.noise = noise;
          Simulation sim = build_simulation(fd.scene());
          const Agitation& ag = *sim.model->agitation();
          const double scale = tr.kick_scale(fd.gh()) * std::sqrt(fd.Gamma * fd.dt) / mass;
          KickStats stats;
          double worst = 0;
          for (int s = 0; s < 20; ++s) {
            sim.state.velocity.setZero();
            const std::int64_t step = sim.state.step;
            sim.stepper->step(sim.state, *sim.model);
            for (int i = 0; i < sim.state.size(); ++i) {
              const auto r = ag.unit_kick(step, i);
              for (int c = 0; c < 2; ++c) {
                const double x = sim.state.velocity(c, i);
                worst = std::max(worst, std::abs(x - scale * r[c]) / (scale * std::sqrt(1.5)));
                stats.add(x);
              }
            }
          }
          CAPTURE(tr.kick_scale(fd.gh()), worst);
          CHECK(worst < 1e-12);
          stats.check(noise, scale * std::sqrt(1.5));
        }
      }
  }
}

// Reference: bit-for-bit equality (same seed) and a different value for every disk (other
// seed). Two runs of 30 steps from the same scene must agree exactly.
TEST_CASE("free disks: the noise is reproducible for a seed and changes with it", "[agitation]") {
  for (const auto& stepper : granudiff::test::steppers_under_test()) {
    CAPTURE(stepper);
    FreeDisks fd;
    fd.stepper = stepper;
    fd.side = 10;
    auto run = [&](std::uint64_t seed) {
      FreeDisks f = fd;
      f.seed = seed;
      Simulation sim = build_simulation(f.scene());
      for (int s = 0; s < 30; ++s)
        sim.stepper->step(sim.state, *sim.model);
      return sim.state;
    };
    const State a = run(7), b = run(7), c = run(8);
    CHECK((a.velocity == b.velocity).all());
    CHECK((a.position == b.position).all());
    CHECK((a.velocity != c.velocity).all());
  }
}

// Reference: the counter-based keying. Disk k's kick at step s is a pure function of
// (seed, step, k): sqrt(Gamma dt) / m * sqrt(3/2) (2 u - 1) with u the 32-bit uniforms of
// Philox(seed, kicks stream, s, k / 2), words 0-1 for even k and 2-3 for odd k (two disks a call,
// models/agitation.hpp), exactly, whatever the number of disks and the order they are visited in.
TEST_CASE("free disks: the kick of disk k at step s depends only on seed and s and k",
          "[agitation]") {
  const double gamma = 2, Gamma = 0.036, dt = 0.05;
  const Agitation ag{gamma, Gamma, 99};
  const CounterRng rng(99, Stream::kicks);
  const std::int64_t step = 123456789012;
  const double amplitude = std::sqrt(Gamma * dt) * std::sqrt(1.5) / 2.0; // mass 2

  SECTION("apply_agitation from rest: the formula, for 1000 disks and for 7") {
    const Particles big = Particles::binary(1000, 0.5, 0.7, 2.0);
    const Particles small = Particles::binary(7, 0.5, 0.7, 2.0);
    Eigen::Array2Xd v_big = Eigen::Array2Xd::Zero(2, 1000), v_small = Eigen::Array2Xd::Zero(2, 7);
    apply_agitation(ag, big, step, dt, v_big);
    apply_agitation(ag, small, step, dt, v_small);
    for (int k = 0; k < 1000; ++k) {
      // Two disks a Philox call: counter (step, k / 2), words 0-1 (even k) or 2-3 (odd k).
      const auto u = rng.uniform4_32(static_cast<std::uint64_t>(step), k / 2);
      const int w = 2 * (k % 2);
      CHECK(v_big(0, k) == Approx(amplitude * (2 * u[w] - 1)).epsilon(1e-14));
      CHECK(v_big(1, k) == Approx(amplitude * (2 * u[w + 1] - 1)).epsilon(1e-14));
    }
    CHECK((v_small == v_big.leftCols(7)).all());
    // Visiting the disks backwards gives the same kicks.
    for (int k = 999; k >= 0; --k) {
      const auto r = ag.unit_kick(step, k);
      CHECK(v_big(0, k) == std::sqrt(Gamma * dt) * 0.5 * r[0]);
      CHECK(v_big(1, k) == std::sqrt(Gamma * dt) * 0.5 * r[1]);
    }
    // Another step gives other kicks.
    Eigen::Array2Xd v_next = Eigen::Array2Xd::Zero(2, 1000);
    apply_agitation(ag, big, step + 1, dt, v_next);
    CHECK((v_next != v_big).all());
  }

  SECTION("through a stepper: a 100-disk and a 400-disk scene share the kicks of disks 0..99") {
    for (const auto& stepper : granudiff::test::steppers_under_test()) {
      CAPTURE(stepper);
      auto kicked = [&](int side) {
        FreeDisks fd;
        fd.stepper = stepper;
        fd.side = side;
        fd.seed = 99;
        Simulation sim = build_simulation(fd.scene());
        sim.state.step = 5000; // kicks are keyed by the step counter, not by the run's history
        sim.stepper->step(sim.state, *sim.model);
        return Eigen::Array2Xd(sim.state.velocity);
      };
      const Eigen::Array2Xd few = kicked(10), many = kicked(20);
      CHECK((few == many.leftCols(100)).all());
      CHECK((few.abs() > 0).all());
    }
  }
}
