// Convergence orders of every registered stepper on two-disk collisions, and of every ARKODE
// table on a smooth stretch of a contact.
//
// Problems (small R = 0.5 and large R = 0.7 disk, m = 1 each, m_eff = 1/2, Kn = Kt = 2e5):
//  - head-on, relative speed v0 = 2, frictionless, elastic (gamma_n = 0) and damped (gamma_n = 5);
//  - oblique, the same normal approach plus a relative tangential velocity 1 (mu = 0.1): the
//    contact slides over its whole duration (|F_t| = mu F_n), with elastic normal force.
// Measured: the restitution coefficient and the final velocities and spins (a fixed time after
// separation, where they no longer change), error = largest deviation from the reference.
//
// Step sizes dt = t_c / n (t_c the elastic Hertz contact time), and the disks start 3.3 steps'
// flight before contact in a fixed contact geometry: onset (and, for the elastic impacts,
// release) fall at the same phase of a step for every n, so the error constant is the same
// across n and the fitted slope is the order. (With a phase that varies with n the error
// scatters by a factor of a few around the same power law.)
//
// Theory for the expected collision orders (a Hertz contact is not smooth):
//  - F ~ delta^{3/2} ~ tau^{3/2} after onset and before release: any Runge-Kutta-type step
//    integrates this with a quadrature error O(dt^{5/2}), so an exact restart at onset (ARKODE
//    root finding) does not restore orders above 5/2: dormand-prince measures 2.5.
//  - Velocity Verlet is time-symmetric and its modified energy equals the energy in free flight,
//    so its O(dt^2) cancels in the restitution coefficient and the onset/release term O(dt^{5/2})
//    remains: 2.5 (its positions are second order).
//  - Normal damping makes the force jump by gamma_n |v_n| at onset: a scheme that does not
//    restart there errs by O(dt) in the impulse (for Verlet, gamma_n v0 dt (1/2 - phase)):
//    order 1. ARKODE restarts at onset just inside the contact and at the point where the total
//    normal force clamps at 0 (a kink), so it keeps 2.5.
//  - Sliding friction F_t = mu F_n is smooth while it slides; the frictional case asserts a lower
//    bound, the scheme's order on smooth stretches capped at 5/2, since the error there need not
//    be in its asymptotic regime.
// The expected orders are each stepper's registry row (CollisionOrders, the reasons beside it in
// the stepper's own .cpp: StepperRow).
#include "integrators/arkode/arkode_erk.hpp"
#include "tests/problems/steppers.hpp"
#include "tests/problems/two_disk.hpp"

#include <catch2/catch.hpp>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <gsl/gsl_sf_gamma.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace {

using granudiff::Simulation;
using granudiff::test::TwoDisk;

constexpr double kKn = 2e5, kMeff = 0.5, kV0 = 2.0;

double delta_max(double v0) {
  return std::pow(5 * kMeff * v0 * v0 / (4 * kKn), 0.4);
}
// t_c = 2 (2/5) B(2/5, 1/2) delta_max / v0
double contact_time(double v0) {
  return 2 * 0.4 * gsl_sf_beta(0.4, 0.5) * delta_max(v0) / v0;
}

// Least-squares slope of log(err) against log(dt).
double fitted_slope(const std::vector<double>& dt, const std::vector<double>& err) {
  const std::size_t n = dt.size();
  double mx = 0, my = 0;
  for (std::size_t k = 0; k < n; ++k)
    mx += std::log(dt[k]) / n, my += std::log(err[k]) / n;
  double sxy = 0, sxx = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double x = std::log(dt[k]) - mx;
    sxy += x * (std::log(err[k]) - my), sxx += x * x;
  }
  return sxy / sxx;
}

// Outcome of an impact: e = -v_n(after) / v_n(before) along the normal at onset (the x axis;
// the line of centres keeps turning in an oblique free flight), both disks' velocities, and the
// spins times the radii (velocities too).
using Outcome = std::array<double, 7>;

double normal_velocity(const Simulation& sim) {
  return sim.state.velocity(0, 1) - sim.state.velocity(0, 0); // (v_0 - v_1) . n, n = -x
}

struct Impact {
  double gamma_n = 0, mu = 0, vt = 0; // vt: relative tangential velocity
};

// Disk 0 at (1, 1), disk 1 at (2.2, 1) at contact onset (small coordinates keep the rounding of
// the overlap small), reached after (3 + 0.3) dt of free flight.
TwoDisk impact_problem(const Impact& im, const std::string& stepper, double dt) {
  TwoDisk p;
  p.kn = kKn;
  p.kt = kKn;
  p.mu = im.mu;
  p.gamma_n = im.gamma_n;
  p.stepper = stepper;
  p.dt = dt;
  p.v0 = {0.5 * kV0, 0.5 * im.vt};
  p.v1 = {-0.5 * kV0, -0.5 * im.vt};
  const double t_on = 3.3 * dt;
  p.x0 = {1.0 - p.v0[0] * t_on, 1.0 - p.v0[1] * t_on};
  p.x1 = {1.0 + p.r_small + p.r_large - p.v1[0] * t_on, 1.0 - p.v1[1] * t_on};
  return p;
}

Outcome run_impact(const Impact& im, const std::string& stepper, int n,
                   const std::function<void(granudiff::Scene&)>& adjust = {}) {
  const double dt = contact_time(kV0) / n;
  granudiff::Scene scene = impact_problem(im, stepper, dt).scene();
  if (adjust) adjust(scene);
  Simulation sim = granudiff::build_simulation(scene);
  const double vn_before = normal_velocity(sim);
  const long steps = 3 + n + n / 4 + 4; // to 1.25 t_c after onset: well separated
  for (long k = 0; k < steps; ++k)
    sim.stepper->step(sim.state, *sim.model);
  REQUIRE(granudiff::test::gap(sim) > 0);
  const auto& v = sim.state.velocity;
  const auto& w = sim.state.omega;
  const auto& r = sim.model->particles().radius;
  return {-normal_velocity(sim) / vn_before,
          v(0, 0),
          v(1, 0),
          v(0, 1),
          v(1, 1),
          r[0] * w[0],
          r[1] * w[1]};
}

double distance(const Outcome& a, const Outcome& b) {
  double d = 0;
  for (std::size_t k = 0; k < a.size(); ++k)
    d = std::max(d, std::abs(a[k] - b[k]));
  return d;
}

// Reference for the head-on impacts: GSL rk8pd on the overlap ODE
// m_eff delta'' = -max(0, Kn delta^{3/2} + gamma_n delta') from delta = 0, delta' = v0, to well
// after separation; e = -delta'(end) / v0. Head-on with equal masses the disks leave with
// -+ e v0 / 2 and no spin.
int overlap_rhs(double, const double y[], double f[], void* params) {
  const double gamma_n = *static_cast<double*>(params);
  const double d = y[0];
  const double fn = d > 0 ? std::max(0.0, kKn * d * std::sqrt(d) + gamma_n * y[1]) : 0.0;
  f[0] = y[1];
  f[1] = -fn / kMeff;
  return GSL_SUCCESS;
}

double reference_restitution(double gamma_n, double tol) {
  gsl_odeiv2_system sys{overlap_rhs, nullptr, 2, &gamma_n};
  gsl_odeiv2_driver* d = gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-9, tol, tol);
  double y[2] = {0.0, kV0}, t = 0;
  const int status = gsl_odeiv2_driver_apply(d, &t, 3 * contact_time(kV0), y);
  gsl_odeiv2_driver_free(d);
  REQUIRE(status == GSL_SUCCESS);
  REQUIRE(y[0] < 0); // separated
  return -y[1] / kV0;
}

Outcome head_on_reference(double gamma_n) {
  const double e = reference_restitution(gamma_n, 1e-14);
  // The reference's own convergence: a 100 times looser tolerance moves it by < 1e-11.
  REQUIRE(std::abs(reference_restitution(gamma_n, 1e-12) - e) < 1e-11);
  return {e, -0.5 * e * kV0, 0.0, 0.5 * e * kV0, 0.0, 0.0, 0.0};
}

const std::vector<int> kSteps = {32, 64, 128, 256, 512}; // steps per contact time

double collision_slope(const Impact& im, const std::string& stepper, const Outcome& ref) {
  std::vector<double> dts, errs;
  for (const int n : kSteps) {
    const double err = distance(run_impact(im, stepper, n), ref);
    CAPTURE(n, err);
    REQUIRE(err > 1e-12); // well above the reference's accuracy and round-off
    dts.push_back(contact_time(kV0) / n);
    errs.push_back(err);
  }
  const double slope = fitted_slope(dts, errs);
  INFO("errors " << errs[0] << " ... " << errs.back() << ", fitted slope " << slope);
  return slope;
}

} // namespace

// Reference: GSL rk8pd on the overlap ODE (tolerance 1e-14, checked against 1e-12); fitted
// slope over dt = t_c / {32 ... 512} within 0.3 of the row's elastic and damped orders.
TEST_CASE("head-on collisions: restitution and final velocities converge at the expected "
          "order (GSL rk8pd reference, slope within 0.3)",
          "[orders][two-disk]") {
  const Outcome elastic = head_on_reference(0.0), damped = head_on_reference(5.0);
  REQUIRE(std::abs(elastic[0] - 1) < 1e-12); // the elastic impact conserves energy exactly
  REQUIRE(damped[0] < 0.95);                 // and the damping acts
  for (const auto& name : granudiff::test::steppers_under_test()) {
    const granudiff::CollisionOrders& expected = granudiff::test::traits(name).collision;
    DYNAMIC_SECTION(name << ", elastic") {
      const double slope = collision_slope({0.0, 0.0, 0.0}, name, elastic);
      if (expected.elastic_at_least)
        CHECK(slope >= expected.elastic - 0.3);
      else
        CHECK(slope == Approx(expected.elastic).margin(0.3));
    }
    DYNAMIC_SECTION(name << ", gamma_n = 5") {
      CHECK(collision_slope({5.0, 0.0, 0.0}, name, damped) == Approx(expected.damped).margin(0.3));
    }
  }
}

// Reference: a converged very-fine-step run (ARKODE dormand-prince, fixed step t_c / 8192),
// confirmed by two runs that share neither its steps nor its scheme: velocity Verlet at
// t_c / 32768 and ARKODE adaptive at rtol 1e-12 agree with it within 1e-9. Asserted: the slope
// is at least the row's frictional order minus 0.3, and the contact really slides.
// This is a self-convergence check (for the arkode row literally: arkode against itself at a
// finer step): it shows that each stepper converges, and how fast, to one numerical answer, not
// that the answer is right. Correctness stays with the closed forms: the head-on test above
// (GSL rk8pd on the overlap ODE) and the rigid-impulse sliding formulas of
// test_two_disk_oblique.
TEST_CASE("sliding oblique collision: the error falls at least at the expected order "
          "(self-convergence against arkode at t_c/8192)",
          "[orders][two-disk][friction]") {
  const Impact sliding{0.0, 0.1, 1.0};
  const Outcome ref = run_impact(sliding, "arkode", 8192);
  const Outcome verlet = run_impact(sliding, "verlet", 32768);
  const Outcome adaptive = run_impact(sliding, "arkode", 1, [](granudiff::Scene& s) {
    s.integrator.adaptive = true;
    s.integrator.rtol = 1e-12;
    s.integrator.atol = 1e-15;
  });
  CAPTURE(distance(ref, verlet), distance(ref, adaptive));
  REQUIRE(distance(ref, verlet) < 1e-9);
  REQUIRE(distance(ref, adaptive) < 1e-9);
  REQUIRE(std::abs(ref[6]) > 0.1); // friction spun the large disk up
  REQUIRE(ref[0] < 1);             // and took energy out of the normal motion's partner
  for (const auto& name : granudiff::test::steppers_under_test()) {
    const granudiff::CollisionOrders& expected = granudiff::test::traits(name).collision;
    DYNAMIC_SECTION(name) {
      CHECK(collision_slope(sliding, name, ref) > expected.frictional_min - 0.3);
    }
  }
}

// Reference: GSL rk8pd (tolerance 1e-15) of the overlap ODE from maximal compression,
// delta = delta_max, delta' = 0, over 0.3 t_c: the disks stay in contact and the force is smooth
// (damping far below the elastic force), so each table shows its own order. Error: the largest
// velocity deviation over both disks, relative to v0. The step counts keep the errors between
// about 1e-4 and 1e-11, well above round-off.
TEST_CASE("ARKODE fixed step: every table converges at its order on a smooth stretch of a "
          "contact (GSL rk8pd reference, slope within 0.3)",
          "[orders][arkode]") {
  const double tc = contact_time(kV0), dmax = delta_max(kV0), span = 0.3 * tc;
  const std::map<std::string, std::vector<int>> steps = {
      {"heun-euler", {8, 16, 32, 64, 128}},
      {"bogacki-shampine", {4, 8, 16, 32, 64}},
      {"dormand-prince", {3, 4, 6, 8, 12, 16}},
      {"verner", {3, 4, 6, 8, 12, 16}},
      {"fehlberg", {1, 2, 3, 4, 5}},
  };
  REQUIRE(steps.size() == granudiff::arkode_table_names().size());
  for (const double gamma_n : {0.0, 5.0}) {
    double y[2] = {dmax, 0.0}, t = 0;
    double g = gamma_n;
    gsl_odeiv2_system sys{overlap_rhs, nullptr, 2, &g};
    gsl_odeiv2_driver* d =
        gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-6, 1e-15, 1e-15);
    REQUIRE(gsl_odeiv2_driver_apply(d, &t, span, y) == GSL_SUCCESS);
    gsl_odeiv2_driver_free(d);
    REQUIRE(y[0] > 0.5 * dmax); // still well inside the contact
    for (const auto& table : granudiff::arkode_table_names()) {
      DYNAMIC_SECTION(table << ", gamma_n = " << gamma_n) {
        std::vector<double> dts, errs;
        for (const int n : steps.at(table)) {
          TwoDisk p;
          p.kn = kKn;
          p.mu = 0;
          p.gamma_n = gamma_n;
          p.stepper = "arkode";
          p.dt = span / n;
          p.x0 = {1.0, 1.0};
          p.x1 = {3.0, 1.0};
          granudiff::Scene scene = p.scene();
          scene.integrator.table = granudiff::erk_table_kind(table);
          Simulation sim = granudiff::build_simulation(scene);
          // Start at maximal compression (a scene may not start overlapping; the state may).
          sim.state.position(0, 1) = 1.0 + p.r_small + p.r_large - dmax;
          for (int k = 0; k < n; ++k)
            sim.stepper->step(sim.state, *sim.model);
          // delta' = -(v_0 - v_1) . n = v_0x - v_1x here; the reference splits it -+ 1/2.
          const auto& v = sim.state.velocity;
          const double err =
              std::max({std::abs(v(0, 0) - 0.5 * y[1]), std::abs(v(0, 1) + 0.5 * y[1]),
                        std::abs(v(1, 0)), std::abs(v(1, 1))}) /
              kV0;
          CAPTURE(n, err);
          REQUIRE(err > 1e-13);
          dts.push_back(p.dt);
          errs.push_back(err);
        }
        const double slope = fitted_slope(dts, errs);
        CAPTURE(errs.front(), errs.back(), slope);
        CHECK(slope ==
              Approx(granudiff::arkode_table_order(granudiff::erk_table_kind(table))).margin(0.3));
      }
    }
  }
}

// Reference: the same GSL rk8pd solutions of the head-on impacts. ARKODE adaptive with one
// macro step per contact time (so that the error controller, not the macro step, chooses the
// steps), rtol = 1e-4 ... 1e-10, atol = 1e-3 rtol. Asserted: the error stays below 10 rtol, it
// falls over every hundredfold tightening, and fitted over the range it is proportional to rtol
// (slope 0.7 ... 1.3). Damped, it also falls at every tenfold tightening. Not so elastic: the
// errors made at onset and at release have opposite signs in e and cancel in part, by an amount
// that depends on the steps chosen (measured: rtol 1e-6 gives 5e-8, rtol 1e-7 gives 5e-7).
TEST_CASE("ARKODE adaptive: the collision error falls in proportion to rtol (GSL rk8pd "
          "reference)",
          "[orders][arkode][adaptive]") {
  for (const double gamma_n : {0.0, 5.0}) {
    DYNAMIC_SECTION("gamma_n = " << gamma_n) {
      const Outcome ref = head_on_reference(gamma_n);
      std::vector<double> tols, errs;
      for (int k = 4; k <= 10; ++k) {
        const double rtol = std::pow(10.0, -k);
        const double err = distance(run_impact({gamma_n, 0, 0}, "arkode", 1,
                                               [rtol](granudiff::Scene& s) {
                                                 s.integrator.adaptive = true;
                                                 s.integrator.rtol = rtol;
                                                 s.integrator.atol = 1e-3 * rtol;
                                               }),
                                    ref);
        tols.push_back(rtol);
        errs.push_back(err);
      }
      for (std::size_t k = 0; k < errs.size(); ++k) {
        CAPTURE(tols[k], errs[k]);
        CHECK(errs[k] < 10 * tols[k]);
        if (k >= 2) CHECK(errs[k] < errs[k - 2]);
        if (k >= 1 && gamma_n > 0) CHECK(errs[k] < errs[k - 1]);
      }
      const double slope = fitted_slope(tols, errs);
      CAPTURE(slope);
      CHECK(slope > 0.7);
      CHECK(slope < 1.3);
    }
  }
}
