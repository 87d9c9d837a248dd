// Conservation laws through a two-disk collision (small R = 0.5 and large R = 0.7 disk, m = 1,
// Kn = Kt = 2e5): linear momentum (exact up to rounding for every stepper and contact law, since
// the pair forces are opposite), angular momentum (exact up to rounding for the symplectic
// steppers, since both lever arms end at the contact point; to the order of the others), energy
// of an elastic frictionless impact (to the stepper's order), and invariance of a collision under
// a shift across the periodic boundary. What each stepper is expected to do is its row in
// tests/problems/steppers.hpp.
#include "tests/problems/steppers.hpp"
#include "tests/problems/two_disk.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace {

using granudiff::Simulation;
using granudiff::test::TwoDisk;

// Oblique impact with spins: disk 0 at (9, 10) moving (1, 0.3) with spin 5, disk 1 at
// (10.3, 10.8) moving (-1, 0) with spin -3; impact parameter about 0.6 (R_0 + R_1 = 1.2).
TwoDisk oblique(double mu, double gamma_n, const std::string& stepper, double dt = 2e-5) {
  TwoDisk p;
  p.mu = mu;
  p.gamma_n = gamma_n;
  p.stepper = stepper;
  p.dt = dt;
  p.x0 = {9.0, 10.0};
  p.x1 = {10.3, 10.8};
  p.v0 = {1.0, 0.3};
  p.v1 = {-1.0, 0.0};
  p.w0 = 5.0;
  p.w1 = -3.0;
  return p;
}

double radius(const TwoDisk& p, int i) {
  return i == 0 ? p.r_small : p.r_large;
}
double inertia(const TwoDisk& p, int i) {
  return 0.5 * radius(p, i) * radius(p, i);
} // m R^2/2

std::array<double, 2> momentum(const Simulation& s) {
  const auto& v = s.state.velocity; // m = 1
  return {v(0, 0) + v(0, 1), v(1, 0) + v(1, 1)};
}

// L = sum m (x cross v) + sum I omega about the origin; `scale` gets sum of the magnitudes.
double angular_momentum(const Simulation& s, const TwoDisk& p, double* scale = nullptr) {
  const auto& x = s.state.position;
  const auto& v = s.state.velocity;
  double l = 0, mag = 0;
  for (int i = 0; i < 2; ++i) {
    const double orbital = x(0, i) * v(1, i) - x(1, i) * v(0, i);
    const double spin = inertia(p, i) * s.state.omega[i];
    l += orbital + spin;
    mag += std::abs(orbital) + std::abs(spin);
  }
  if (scale) *scale = mag;
  return l;
}

double kinetic_energy(const Simulation& s, const TwoDisk& p) {
  double e = 0;
  for (int i = 0; i < 2; ++i)
    e += 0.5 * s.state.velocity.col(i).square().sum() +
         0.5 * inertia(p, i) * s.state.omega[i] * s.state.omega[i];
  return e;
}

// Kinetic plus Hertz potential (2/5) Kn delta^{5/2}: conserved by the exact elastic dynamics.
double total_energy(const Simulation& s, const TwoDisk& p) {
  const double delta = -granudiff::test::gap(s);
  return kinetic_energy(s, p) + (delta > 0 ? 0.4 * p.kn * std::pow(delta, 2.5) : 0.0);
}

// Values in scientific notation for CAPTURE (Catch prints fixed-point, which hides small errors).
std::string sci(const std::vector<double>& values) {
  std::string out;
  char buf[32];
  for (const double v : values) {
    std::snprintf(buf, sizeof buf, "%s%.3e", out.empty() ? "" : " ", v);
    out += buf;
  }
  return out;
}

// Least-squares slope of log(err) against log(dt).
double loglog_slope(const std::vector<double>& dt, const std::vector<double>& err) {
  const std::size_t n = dt.size();
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double x = std::log(dt[k]), y = std::log(err[k]);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

struct FrictionCase {
  double mu, gamma_n;
};
constexpr FrictionCase kCases[] = {{0.0, 0.0}, {0.0, 5.0}, {0.1, 0.0},
                                   {0.1, 5.0}, {0.5, 0.0}, {0.5, 5.0}};

constexpr long kMaxSteps = 200000;

// Rounding floor of the relative angular-momentum error: up to 5e-13 accumulates over the 8000
// steps at dt = 2e-5 (positions of order 10). Values below 20 times that carry no slope.
constexpr double kRoundingFloor = 1e-11;

} // namespace

TEST_CASE("Linear momentum sum m v is conserved through an oblique collision with spins "
          "with and without friction and damping (1e-12 of sum m|v|)",
          "[conservation][momentum]") {
  for (const auto& stepper : granudiff::test::steppers_under_test()) {
    for (const FrictionCase& fc : kCases) {
      DYNAMIC_SECTION(stepper << ", mu = " << fc.mu << ", gamma_n = " << fc.gamma_n) {
        const TwoDisk p = oblique(fc.mu, fc.gamma_n, stepper);
        Simulation sim = granudiff::build_simulation(p.scene());
        const auto p0 = momentum(sim);
        const double scale = std::hypot(p.v0[0], p.v0[1]) + std::hypot(p.v1[0], p.v1[1]);
        double worst = 0;
        const auto c = granudiff::test::collide(sim, kMaxSteps, [&](const Simulation& s) {
          const auto pk = momentum(s);
          worst = std::max(worst, std::hypot(pk[0] - p0[0], pk[1] - p0[1]) / scale);
        });
        REQUIRE(c.separated);
        CAPTURE(worst);
        CHECK(worst < 1e-12);
        // The collision did happen: disk 0's velocity turned.
        CHECK(std::abs(sim.state.velocity(0, 0) - p.v0[0]) > 0.1);
      }
    }
  }
}

namespace {
struct AngularMomentumRun {
  double worst = 0;            // largest |L - L0| / sum of |terms| during the run
  double full_radius_leak = 0; // time integral of the torque a lever arm R would leave
  double omega0 = 0, omega1 = 0;
};

AngularMomentumRun angular_momentum_run(const TwoDisk& p) {
  Simulation sim = granudiff::build_simulation(p.scene());
  double scale = 0;
  const double l0 = angular_momentum(sim, p, &scale);
  AngularMomentumRun out;
  granudiff::Forces f;
  const auto c = granudiff::test::collide(sim, kMaxSteps, [&](const Simulation& s) {
    out.worst = std::max(out.worst, std::abs(angular_momentum(s, p) - l0) / scale);
    // Observer evaluation (stored history, const): F_t = F_0 . t, t = z x n.
    s.model->evaluate(s.state, 0.0, f);
    const double delta = -granudiff::test::gap(s);
    if (delta <= 0) return;
    const auto& x = s.state.position;
    const double dx = x(0, 0) - x(0, 1), dy = x(1, 0) - x(1, 1), r = std::hypot(dx, dy);
    const double ft = (-f.force(0, 0) * dy + f.force(1, 0) * dx) / r;
    out.full_radius_leak += p.dt * delta * ft;
  });
  REQUIRE(c.separated);
  out.full_radius_leak /= scale;
  out.omega0 = sim.state.omega[0];
  out.omega1 = sim.state.omega[1];
  return out;
}
} // namespace

TEST_CASE("Angular momentum about the origin (sum m x cross v + sum I omega with I = m R^2/2) "
          "through an oblique collision with spins: 1e-9 relative for symplectic steppers - "
          "the others converge at least at their order and stay below 5e-6",
          "[conservation][angular_momentum]") {
  // With the contact-point lever arms l = R - delta/2 (l_0 + l_1 = r) the orbital torque r F_t of
  // the pair cancels the spin torques -(l_0 + l_1) F_t exactly, so the exact dynamics conserves
  // L. A lever arm R would leave a net torque -delta F_t; its time integral (relative, about
  // 6e-5 here with friction) is accumulated to show that the test would see it.
  // Symplectic steppers (Verlet family) conserve this quadratic invariant of pair forces to
  // rounding: 1e-9. The others (Runge-Kutta, Euler) conserve it only to truncation error: e.g.
  // explicit Euler changes L by h^2 sum_i v_i x F_i per step exactly (first order), and
  // stochastic Heun by (h^3/4) sum_i F_i x F~_i / m_i, F~ the predictor's force, with
  // F~ - F = O(h) (third order: faster than its order 2). For them the largest violation is
  // measured at dt = 3.2e-4 .. 2e-5 (halvings) and its fitted slope over the values above the
  // rounding floor (kRoundingFloor) must be at least the collision order - 0.3 (measured: euler
  // 1.00 .. 1.02, heun 2.97 .. 3.00; arkode, dormand-prince, is at rounding, 1e-14, at every dt);
  // at the test's dt = 2e-5 it must stay below 5e-6 (euler: 0.85e-6 .. 1.8e-6), a tenth of the
  // lever-arm leak that the frictional cases must still resolve (asserted > 10 x the bound).
  const std::vector<double> dts = {3.2e-4, 1.6e-4, 8e-5, 4e-5, 2e-5}; // the last: the test's dt
  for (const auto& stepper : granudiff::test::steppers_under_test()) {
    const auto& tr = granudiff::test::traits(stepper);
    const double bound = tr.symplectic ? 1e-9 : 5e-6;
    for (const FrictionCase& fc : kCases) {
      DYNAMIC_SECTION(stepper << ", mu = " << fc.mu << ", gamma_n = " << fc.gamma_n) {
        const TwoDisk p = oblique(fc.mu, fc.gamma_n, stepper, dts.back());
        const AngularMomentumRun run = angular_momentum_run(p);
        CAPTURE(tr.symplectic, bound, sci({run.worst}), run.full_radius_leak);
        CHECK(run.worst < bound);
        if (!tr.symplectic) {
          std::vector<double> worst, fit_dt, fit_worst;
          for (std::size_t k = 0; k + 1 < dts.size(); ++k)
            worst.push_back(
                angular_momentum_run(oblique(fc.mu, fc.gamma_n, stepper, dts[k])).worst);
          worst.push_back(run.worst);
          for (std::size_t k = 0; k < dts.size(); ++k)
            if (worst[k] > kRoundingFloor) fit_dt.push_back(dts[k]), fit_worst.push_back(worst[k]);
          CAPTURE(sci(worst), tr.collision_order());
          if (fit_dt.size() >= 2) {
            const double slope = loglog_slope(fit_dt, fit_worst);
            CAPTURE(slope);
            CHECK(slope > tr.collision_order() - 0.3);
          }
        }
        if (fc.mu > 0) {
          // Friction acted (spins changed), and a lever arm R would miss by far more than the
          // bound.
          CHECK(std::abs(run.omega0 - p.w0) > 0.1);
          CHECK(std::abs(run.full_radius_leak) > std::max(1e-6, 10 * bound));
        } else {
          CHECK(run.omega0 == p.w0);
          CHECK(run.omega1 == p.w1);
        }
      }
    }
  }
}

TEST_CASE("Elastic frictionless collision: the largest total-energy error during the contact "
          "(kinetic + Hertz potential) falls as dt^p with p >= collision order - 0.3",
          "[conservation][energy]") {
  // dt = 4e-4 .. 5e-5: about 40 to 340 steps per contact (t_c about 0.017).
  // Expected: the collision order (tests/problems/steppers.hpp), e.g. 2 for Verlet, 1 for Euler.
  const std::vector<double> dts = {4e-4, 2e-4, 1e-4, 5e-5};
  for (const auto& stepper : granudiff::test::steppers_under_test()) {
    const double order = granudiff::test::traits(stepper).collision_order();
    DYNAMIC_SECTION(stepper) {
      std::vector<double> err;
      for (const double dt : dts) {
        const TwoDisk p = oblique(0.0, 0.0, stepper, dt);
        Simulation sim = granudiff::build_simulation(p.scene());
        const double e0 = total_energy(sim, p);
        double worst = 0;
        const auto c = granudiff::test::collide(sim, kMaxSteps, [&](const Simulation& s) {
          worst = std::max(worst, std::abs(total_energy(s, p) - e0) / e0);
        });
        REQUIRE(c.separated);
        err.push_back(worst);
      }
      const double slope = loglog_slope(dts, err);
      CAPTURE(sci(err), slope, order);
      // A stepper that resolves the contact to rounding (error floor below 1e-9 already at
      // 40 steps per contact) conserves energy beyond second order; there is no slope to fit.
      if (err.front() > 1e-9)
        CHECK(slope >= order - 0.3);
      else
        CHECK(*std::max_element(err.begin(), err.end()) < 1e-9);
    }
  }
}

TEST_CASE("Elastic frictionless collision: kinetic energy after the contact (RMS relative error "
          "over 16 impacts with sampled onset phase and speed) falls as dt^p with p >= collision "
          "order - 0.3",
          "[conservation][energy]") {
  // After separation the smooth O(dt^2) part of Verlet's energy error is undone (the scheme is
  // symplectic and time-reversible), and what remains comes from the non-smooth force
  // F ~ (t - t_onset)^{3/2} at onset and release: an impulse error of order dt^{5/2} whose sign and
  // size depend on where in a step the contact begins and ends. One collision per dt therefore
  // scatters by factors of up to 20 between halvings; the RMS over impacts that sample the onset
  // phase (golden-ratio sequence) and the contact time (speeds 1 .. 1.3) scales cleanly.
  // Steppers that are not symplectic keep their smooth O(dt^order) error after the contact.
  // Expected: slope >= collision order - 0.3 (1.7 for the second-order steppers, as for Verlet).
  const std::vector<double> dts = {4e-4, 2e-4, 1e-4, 5e-5};
  constexpr int kImpacts = 16;
  for (const auto& stepper : granudiff::test::steppers_under_test()) {
    const double order = granudiff::test::traits(stepper).collision_order();
    DYNAMIC_SECTION(stepper) {
      std::vector<double> rms;
      for (const double dt : dts) {
        double sum = 0;
        for (int k = 0; k < kImpacts; ++k) {
          TwoDisk p = oblique(0.0, 0.0, stepper, dt);
          const double speed = 1 + 0.02 * k;
          for (double& v : p.v0)
            v *= speed;
          for (double& v : p.v1)
            v *= speed;
          const double phase = k * 0.6180339887498949 - std::floor(k * 0.6180339887498949);
          p.x1[0] += 2 * dt * speed * phase; // closing speed along x is 2 * speed
          Simulation sim = granudiff::build_simulation(p.scene());
          const double e0 = kinetic_energy(sim, p);
          const auto c = granudiff::test::collide(sim, kMaxSteps);
          REQUIRE(c.separated);
          const double rel = (kinetic_energy(sim, p) - e0) / e0;
          sum += rel * rel;
        }
        rms.push_back(std::sqrt(sum / kImpacts));
      }
      const double slope = loglog_slope(dts, rms);
      CAPTURE(sci(rms), slope, order);
      if (rms.front() > 1e-9)
        CHECK(slope >= order - 0.3);
      else
        CHECK(*std::max_element(rms.begin(), rms.end()) < 1e-9);
    }
  }
}

namespace {
struct Shifted {
  const char* name;
  std::array<double, 2> x0, x1;   // in the middle of the box
  std::array<double, 2> x0s, x1s; // straddling the boundary (the same pair, shifted)
  std::array<double, 2> v0, v1;
};
// Box 20 x 20; the shifted pair has its centres on opposite sides of the boundary.
constexpr Shifted kShifted[] = {
    {"across x", {9.0, 10.0}, {10.3, 10.4}, {19.0, 10.0}, {0.3, 10.4}, {1.0, 0.3}, {-1.0, 0.0}},
    {"across y", {10.0, 9.4}, {10.5, 10.6}, {10.0, 19.4}, {10.5, 0.6}, {0.3, 1.0}, {-0.2, -1.0}},
    {"across the corner",
     {9.6, 9.4},
     {10.1, 10.6},
     {19.6, 19.4},
     {0.1, 0.6},
     {0.3, 1.0},
     {-0.2, -1.0}},
};
} // namespace

TEST_CASE("Periodic box: a collision straddling the boundary gives the same final velocities "
          "and spins and displacements as in the middle of the box (1e-10 relative)",
          "[conservation][periodic]") {
  for (const auto& stepper : granudiff::test::steppers_under_test()) {
    for (const Shifted& sh : kShifted) {
      DYNAMIC_SECTION(stepper << ", " << sh.name) {
        TwoDisk p = oblique(0.5, 5.0, stepper);
        p.periodic = true;
        p.v0 = sh.v0;
        p.v1 = sh.v1;
        auto run = [&](std::array<double, 2> x0, std::array<double, 2> x1) {
          TwoDisk q = p;
          q.x0 = x0;
          q.x1 = x1;
          Simulation sim = granudiff::build_simulation(q.scene());
          const Eigen::Array2Xd start = sim.state.position;
          const auto c = granudiff::test::collide(sim, kMaxSteps);
          REQUIRE(c.separated);
          Eigen::ArrayXd out(8); // v (4), omega (2), displacement of disk 0 (2)
          out << sim.state.velocity(0, 0), sim.state.velocity(1, 0), sim.state.velocity(0, 1),
              sim.state.velocity(1, 1), sim.state.omega[0], sim.state.omega[1],
              sim.state.position(0, 0) - start(0, 0), sim.state.position(1, 0) - start(1, 0);
          return out;
        };
        const Eigen::ArrayXd middle = run(sh.x0, sh.x1);
        const Eigen::ArrayXd edge = run(sh.x0s, sh.x1s);
        const double scale = middle.abs().maxCoeff();
        const double diff = (edge - middle).abs().maxCoeff() / scale;
        CAPTURE(middle.transpose(), edge.transpose(), diff);
        // Rounding floor: the overlap (about 1e-2) is a difference of positions of order 10, so
        // each step loses about 2000 ulp of it; a plain translation of the same collision inside
        // the box, touching no boundary, differs by up to 2.6e-11 (measured). A wrong minimum
        // image or a folded position would differ at order 1.
        CHECK(diff < 1e-10);
        // The collision happened at the boundary: velocities changed, and friction turned the
        // spins (by 0.018 to 0.6 here).
        CHECK(std::abs(edge[0] - sh.v0[0]) + std::abs(edge[1] - sh.v0[1]) > 0.1);
        CHECK(std::abs(edge[4] - p.w0) > 0.01);
        CHECK(std::abs(edge[5] - p.w1) > 0.01);
      }
    }
  }
}
