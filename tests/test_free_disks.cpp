// Free disks under background damping and random kicks: the discrete noise convention of
// models/agitation.hpp, checked through the steppers.
//
// Per step every disk gets v <- exp(-gamma dt) v + sqrt(Gamma dt) R / m, each component of R of
// variance 1/2 (uniform on [-sqrt(3/2), sqrt(3/2)], or N(0, 1/2)). A free disk is then an AR(1)
// process with the exact stationary variance (both components)
//   <v^2> = Gamma dt / (m^2 (1 - exp(-2 gamma dt))),
// which differs from the continuum Gamma / (2 gamma m^2) by the factor
// 2 gamma dt / (1 - exp(-2 gamma dt)) = 1.1033 at gamma dt = 0.1, and from the seed's printed
// 2 Gamma convention (Gamma / (gamma m^2)) by a factor 1.81. All statistical tests are within 3
// standard errors; each disk is an independent process (the disks never touch, which the run
// checks), so the standard errors come from the spread of per-disk time averages across disks,
// which needs no model of the time correlation.
#include "models/agitation.hpp"
#include "src/rng.hpp"
#include "src/scene.hpp"
#include "src/simulation.hpp"
#include "tests/problems/steppers.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <sstream>
#include <string>

using namespace granudiff;

namespace {

// Disks on a square lattice of spacing 20 in a periodic box: the run's rms displacement is
// about 1, so they never touch (checked). Contacts would be elastic anyway (mu = gamma_n = 0).
struct FreeDisks {
  int side = 32; // side^2 disks
  double spacing = 20;
  double gamma = 2, Gamma = 0.036, dt = 0.05, mass = 1; // gamma dt = 0.1, <v^2> about 0.01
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
  // Exact stationary <v^2> of the discrete scheme (both components), written out here.
  double exact_v2() const { return Gamma * dt / (mass * mass * (1 - std::exp(-2 * gamma * dt))); }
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
  Eigen::ArrayXd lag_residual; // v(s) . (v(s+1) - exp(-gamma dt) v(s)): mean 0
  long contacts = 0;           // touching pairs summed over all steps (must be 0)
};

Averages run_free(const FreeDisks& fd, int burn_in, int samples) {
  Simulation sim = build_simulation(fd.scene());
  const int n = sim.state.size();
  const double decay = std::exp(-fd.gamma * fd.dt);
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

} // namespace

// Reference: the exact AR(1) stationary variance above (the test's own formula, and
// Agitation::free_v2 must agree with it to 1e-14). Tolerance: 3 standard errors, with the
// continuum value and the seed's 2 Gamma value required to lie beyond 10 standard errors.
// Also zero mean, isotropy, no x-y correlation and the one-step damping factor exp(-gamma dt)
// (lag-1 residual, a martingale increment of mean 0), each within 3 standard errors.
TEST_CASE("free disks: stationary <v^2> = Gamma dt / (m^2 (1 - exp(-2 gamma dt))), 3 SE",
          "[agitation][free]") {
  for (const auto& stepper : granudiff::test::steppers_under_test())
    for (const std::string noise : {"uniform", "gaussian"}) {
      DYNAMIC_SECTION(stepper << ", " << noise << " noise") {
        FreeDisks fd;
        fd.stepper = stepper;
        fd.noise = noise;
        const Agitation ag{fd.gamma, fd.Gamma, fd.seed};
        REQUIRE(ag.free_v2(fd.mass, fd.dt) == Approx(fd.exact_v2()).epsilon(1e-14));
        // Burn-in 150 steps: the memory of v = 0 decays as exp(-2 gamma dt 150) = e^-30.
        const Averages a = run_free(fd, 150, 4000);
        REQUIRE(a.contacts == 0);

        const MeanSe v2 = over_disks(a.vx2 + a.vy2);
        const double exact = fd.exact_v2(), continuum = fd.continuum_v2();
        CAPTURE(v2.mean, v2.se, exact, continuum, (v2.mean - exact) / v2.se,
                (v2.mean - continuum) / v2.se);
        CHECK(std::abs(v2.mean - exact) < 3 * v2.se);
        CHECK(std::abs(v2.mean - continuum) > 10 * v2.se);     // pins the discretisation
        CHECK(std::abs(v2.mean - 2 * continuum) > 10 * v2.se); // pins the factor 2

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

        // Lag 1: <v(s) . v(s+1)> = exp(-gamma dt) <v^2> (exact damping). The first-order
        // factor 1 - gamma dt would leave a residual of (exp(-gamma dt) - 1 + gamma dt) <v^2>.
        const MeanSe lag = over_disks(a.lag_residual);
        const double euler_residual = (std::exp(-fd.gamma * fd.dt) - 1 + fd.gamma * fd.dt) * exact;
        CAPTURE(lag.mean, lag.se, lag.mean / lag.se, euler_residual / lag.se);
        CHECK(std::abs(lag.mean) < 3 * lag.se);
        CHECK(euler_residual > 10 * lag.se); // the test resolves the difference
      }
    }
}

// Reference: <v^2> scales as 1/m^2 (impulse sqrt(Gamma dt) R shared by a mass m), so m = 2
// gives a quarter of the m = 1 value; 3 SE, with the 1/m scaling (half) beyond 10 SE.
TEST_CASE("free disks: mass 2 gives <v^2> = Gamma dt / (4 (1 - exp(-2 gamma dt))), 3 SE",
          "[agitation][free]") {
  for (const auto& stepper : granudiff::test::steppers_under_test()) {
    CAPTURE(stepper);
    FreeDisks fd;
    fd.stepper = stepper;
    fd.mass = 2;
    const Averages a = run_free(fd, 150, 2000);
    REQUIRE(a.contacts == 0);
    const MeanSe v2 = over_disks(a.vx2 + a.vy2);
    const Agitation ag{fd.gamma, fd.Gamma, fd.seed};
    const double exact = fd.exact_v2(), unit_mass = ag.free_v2(1.0, fd.dt);
    CAPTURE(v2.mean, v2.se, exact, (v2.mean - exact) / v2.se);
    REQUIRE(exact == Approx(unit_mass / 4).epsilon(1e-14));
    CHECK(ag.free_v2(fd.mass, fd.dt) == Approx(exact).epsilon(1e-14));
    CHECK(std::abs(v2.mean - exact) < 3 * v2.se);
    CHECK(std::abs(v2.mean - unit_mass / 2) > 10 * v2.se);
  }
}

// Reference: one step from v = 0 leaves each component equal to a single kick
// sqrt(Gamma dt) R_x / m, so |v_x| <= sqrt(Gamma dt) sqrt(3/2) / m (bound approached to 1% by
// the largest of 40960 samples) and the kurtosis <x^4> / <x^2>^2 = 9/5 (uniform; 3 for the
// Gaussian switch), within 3 standard errors of the delta-method estimate
// Var(k) = [Var(x^4) - 2 k Cov(x^4, x^2) <x^2> + k^2 <x^2>^2 Var(x^2)] / (n <x^2>^4).
// The triangular law (sum of two uniforms, kurtosis 2.4) would be 40 SE away.
TEST_CASE("free disks: one-step kicks are bounded by sqrt(Gamma dt) sqrt(3/2) / m, kurtosis 9/5",
          "[agitation][free]") {
  for (const auto& stepper : granudiff::test::steppers_under_test())
    for (const double mass : {1.0, 2.0})
      for (const std::string noise : {"uniform", "gaussian"}) {
        DYNAMIC_SECTION(stepper << ", m = " << mass << ", " << noise << " noise") {
          FreeDisks fd;
          fd.stepper = stepper;
          fd.mass = mass;
          fd.noise = noise;
          Simulation sim = build_simulation(fd.scene());
          const double bound = std::sqrt(fd.Gamma * fd.dt) * std::sqrt(1.5) / mass;
          double largest = 0, m2 = 0, m4 = 0, m6 = 0, m8 = 0;
          long count = 0;
          for (int s = 0; s < 20; ++s) {
            sim.state.velocity.setZero();
            sim.stepper->step(sim.state, *sim.model);
            for (const double x : sim.state.velocity.reshaped()) {
              largest = std::max(largest, std::abs(x));
              const double x2 = x * x;
              m2 += x2, m4 += x2 * x2, m6 += x2 * x2 * x2, m8 += x2 * x2 * x2 * x2;
              ++count;
            }
          }
          m2 /= count, m4 /= count, m6 /= count, m8 /= count;
          const double k = m4 / (m2 * m2);
          const double var_k =
              ((m8 - m4 * m4) - 2 * k * (m6 - m4 * m2) * m2 + k * k * m2 * m2 * (m4 - m2 * m2)) /
              (count * std::pow(m2, 4));
          const double se = std::sqrt(var_k), expected = noise == "uniform" ? 1.8 : 3.0;
          CAPTURE(largest / bound, k, se, (k - expected) / se);
          if (noise == "uniform") {
            CHECK(largest <= bound);
            CHECK(largest > 0.99 * bound);
          }
          CHECK(std::abs(k - expected) < 3 * se);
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
// (seed, step, k): sqrt(Gamma dt) / m * sqrt(3/2) (2 u - 1) with u = Philox(seed, kicks
// stream, s, k), exactly, whatever the number of disks and the order they are visited in.
TEST_CASE("free disks: the kick of disk k at step s depends only on (seed, s, k)", "[agitation]") {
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
      const auto u = rng.uniform2(static_cast<std::uint64_t>(step), k);
      CHECK(v_big(0, k) == Approx(amplitude * (2 * u[0] - 1)).epsilon(1e-14));
      CHECK(v_big(1, k) == Approx(amplitude * (2 * u[1] - 1)).epsilon(1e-14));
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
