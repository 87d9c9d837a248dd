// Head-on collisions of a small (R = 0.5) and a large (R = 0.7) disk, m = 1 each
// (m_eff = 1/2), Kn = 2e5, frictionless, open box. References: the Hertz closed forms for the
// elastic impact and a high-accuracy ODE solution (GSL rk8pd) for the damped one.
#include "tests/problems/steppers.hpp"
#include "tests/problems/two_disk.hpp"

#include <catch2/catch.hpp>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <gsl/gsl_sf_gamma.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using granudiff::Simulation;
using granudiff::test::Collision;
using granudiff::test::TwoDisk;

constexpr double kKn = 2e5;
constexpr double kMeff = 0.5; // m_i m_j / (m_i + m_j), m = 1

// Elastic Hertz impact, m_eff delta'' = -Kn delta^{3/2}: energy balance
// (1/2) m_eff v0^2 = (2/5) Kn delta_max^{5/2} gives delta_max = (5 m_eff v0^2 / (4 Kn))^{2/5}.
double hertz_delta_max(double v0) {
  return std::pow(5 * kMeff * v0 * v0 / (4 * kKn), 0.4);
}

// t_c = 2 (delta_max / v0) int_0^1 (1 - x^{5/2})^{-1/2} dx = 2 (2/5) B(2/5, 1/2) delta_max / v0.
double hertz_contact_time(double v0) {
  return 2 * 0.4 * gsl_sf_beta(0.4, 0.5) * hertz_delta_max(v0) / v0;
}

// Disk 0 (small) moves +x at v0/2, disk 1 (large) -x at v0/2: relative approach speed v0.
// They start (20 + phase) steps' flight apart, so the contact begins almost at once, a fraction
// `phase` into a step. The onset phase matters: the damping force jumps from 0 to gamma_n v0 at
// contact, which costs Verlet an impulse error of order gamma_n v0 dt (1/2 - phase).
constexpr double kPhases[] = {0.05, 0.37, 0.95};

TwoDisk head_on(double v0, double gamma_n, double dt, const std::string& stepper, double phase) {
  TwoDisk p;
  p.kn = kKn;
  p.mu = 0; // frictionless: the tangential law is compiled out
  p.gamma_n = gamma_n;
  p.dt = dt;
  p.stepper = stepper;
  p.x0 = {9.0, 10.0};
  p.x1 = {9.0 + p.r_small + p.r_large + (20 + phase) * dt * v0, 10.0};
  p.v0 = {0.5 * v0, 0.0};
  p.v1 = {-0.5 * v0, 0.0};
  return p;
}

// v_n = (v_0 - v_1) . n with n = (x_0 - x_1) / |x_0 - x_1| (negative on approach).
double normal_velocity(const Simulation& sim) {
  const auto& x = sim.state.position;
  const auto& v = sim.state.velocity;
  const double dx = x(0, 0) - x(0, 1), dy = x(1, 0) - x(1, 1);
  const double r = std::hypot(dx, dy);
  return ((v(0, 0) - v(0, 1)) * dx + (v(1, 0) - v(1, 1)) * dy) / r;
}

struct Outcome {
  Collision c;
  double e; // restitution -v_n(after) / v_n(before)
};

Outcome simulate(const TwoDisk& p, long max_steps) {
  Simulation sim = granudiff::build_simulation(p.scene());
  const double vn_before = normal_velocity(sim);
  Outcome o{granudiff::test::collide(sim, max_steps), 0.0};
  o.e = -normal_velocity(sim) / vn_before;
  return o;
}

// Reference for the damped impact. The model's normal force on disk i is
// F_n = max(0, Kn delta^{3/2} - gamma_n v_n) with v_n = dr/dt = -delta', and the relative
// acceleration is r'' = F_n / m_eff, so
//   m_eff delta'' = -max(0, Kn delta^{3/2} + gamma_n delta')     (clamped, the model)
//   m_eff delta'' = -(Kn delta^{3/2} + gamma_n delta')           (unclamped, attractive end phase)
struct DampedOde {
  double gamma_n;
  bool clamp;
};

int damped_rhs(double, const double y[], double dydt[], void* params) {
  const auto& p = *static_cast<const DampedOde*>(params);
  const double d = std::max(y[0], 0.0); // the root search may step just past delta = 0
  double f = kKn * d * std::sqrt(d) + p.gamma_n * y[1];
  if (p.clamp) f = std::max(0.0, f);
  dydt[0] = y[1];
  dydt[1] = -f / kMeff;
  return GSL_SUCCESS;
}

// e = |delta'| / v0 at the instant delta returns to 0, integrating from delta = 0, delta' = v0
// with rk8pd (rtol 1e-12, atol 1e-14). The zero is located by safeguarded Newton iteration on
// tau -> delta(t_prev + tau), each iterate integrated afresh from the last state with delta > 0.
double reference_restitution(double v0, double gamma_n, bool clamp) {
  DampedOde params{gamma_n, clamp};
  gsl_odeiv2_system sys{damped_rhs, nullptr, 2, &params};
  const double scale = hertz_delta_max(v0) / v0; // contact time scale
  gsl_odeiv2_driver* drv =
      gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-3 * scale, 1e-14, 1e-12);
  auto advance = [&](double& t, double y[2], double t1) {
    if (gsl_odeiv2_driver_apply(drv, &t, t1, y) != GSL_SUCCESS)
      throw std::runtime_error("reference ODE integration failed");
  };

  // Coarse march to bracket the return to delta = 0.
  double t = 0, y[2] = {0.0, v0};
  double t_prev = 0, y_prev[2] = {0.0, v0};
  const double h_out = scale / 50;
  for (int k = 0;; ++k) {
    if (k > 100000) throw std::runtime_error("reference ODE: no separation");
    t_prev = t;
    y_prev[0] = y[0];
    y_prev[1] = y[1];
    advance(t, y, t + h_out);
    if (y[0] <= 0 && k > 0) break;
  }

  // Root of g(tau) = delta(t_prev + tau) in (0, h_out]: g(0) > 0 > g(h_out).
  double lo = 0, hi = h_out, tau = std::min(hi, y_prev[0] / -y_prev[1]);
  double delta_dot_end = y[1];
  for (int it = 0; it < 100; ++it) {
    double ts = t_prev, ys[2] = {y_prev[0], y_prev[1]};
    gsl_odeiv2_driver_reset_hstart(drv, std::min(1e-3 * scale, tau));
    if (tau > 0) advance(ts, ys, t_prev + tau);
    delta_dot_end = ys[1];
    if (std::abs(ys[0]) < 1e-15 * hertz_delta_max(v0)) break;
    (ys[0] > 0 ? lo : hi) = tau;
    const double newton = tau - ys[0] / ys[1];
    tau = (newton > lo && newton < hi) ? newton : 0.5 * (lo + hi);
    if (hi - lo < 1e-15 * scale) break;
  }
  gsl_odeiv2_driver_free(drv);
  return -delta_dot_end / v0;
}

// Least-squares slope of log(err) against log(dt).
double loglog_slope(const std::vector<double>& dt, const std::vector<double>& err) {
  const std::size_t n = dt.size();
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double x = std::log(dt[k]), y = std::log(err[k]);
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

} // namespace

TEST_CASE("Hertz closed forms reproduce the tabulated delta_max and t_c (1e-6 relative)",
          "[two_disk][normal][reference]") {
  // A check of the reference formulas themselves, against independently tabulated values.
  const double v[] = {0.5, 2.0, 10.0};
  const double dmax[] = {3.606750e-3, 1.093362e-2, 3.962233e-2};
  const double tc[] = {2.123131e-2, 1.609033e-2, 1.166194e-2};
  for (int k = 0; k < 3; ++k) {
    CAPTURE(v[k]);
    CHECK(hertz_delta_max(v[k]) == Approx(dmax[k]).epsilon(1e-6));
    CHECK(hertz_contact_time(v[k]) == Approx(tc[k]).epsilon(1e-6));
  }
}

namespace {

// Steps per contact at which restitution 1 is asserted within 1e-4. Symplectic steppers and
// those of collision order 2 or more (tests/problems/steppers.hpp) err far less at 2000. A
// first-order stepper gains energy in proportion to dt: explicit Euler's energy changes by
// (h^2/2)(f^2/m_eff + v^2 f'(delta)) per step, f = Kn delta^{3/2}, which integrated over the exact
// contact (u = delta/delta_max, u'^2 = 1 - u^{5/2}, Beta integrals) gives
//   e - 1 = C / N + O(N^-2),  C = (tau_c / 2) [(5/4) B(8/5, 1/2) + (3/2) B(3/5, 3/2)] = 5.568,
// with tau_c = (4/5) B(2/5, 1/2) = 2.943 and N = t_c/dt steps per contact, whatever v0 (Hertz
// impacts are self-similar). Measured 2.7886e-3 at N = 2000 (C/N = 2.7838e-3). The bound then
// holds from N = 55700 on; first-order steppers are checked at 64 x 2000 = 128000.
int restitution_steps(const granudiff::test::TestedStepper& tr) {
  return tr.symplectic || tr.collision_order() >= 2 ? 2000 : 128000;
}

} // namespace

TEST_CASE("Elastic head-on Hertz impact: delta_max and t_c against the closed forms (0.5%) and "
          "restitution 1 (1e-4) at 2000 steps per contact (first-order steppers: 128000)",
          "[two_disk][normal][elastic]") {
  for (const auto& stepper : granudiff::test::steppers_under_test()) {
    const int n_restitution = restitution_steps(granudiff::test::traits(stepper));
    for (const double v0 : {0.5, 2.0, 10.0}) {
      DYNAMIC_SECTION(stepper << ", v0 = " << v0) {
        const double dmax = hertz_delta_max(v0), tc = hertz_contact_time(v0);
        const double dt = tc / 2000; // 2000 steps per contact
        for (const double phase : kPhases) {
          const Outcome o = simulate(head_on(v0, 0.0, dt, stepper, phase), 100000);
          REQUIRE(o.c.separated);
          const double t_contact = o.c.t_end - o.c.t_start;
          CAPTURE(phase, dmax, o.c.max_overlap, tc, t_contact, o.e, n_restitution);
          CHECK(o.c.max_overlap == Approx(dmax).epsilon(5e-3));
          CHECK(t_contact == Approx(tc).epsilon(5e-3));
          if (n_restitution == 2000) CHECK(std::abs(o.e - 1) < 1e-4);
        }
        // First-order steppers: the self-similar impact at v0 = 2 only (e does not depend on v0).
        if (n_restitution != 2000 && v0 == 2.0)
          for (const double phase : kPhases) {
            const Outcome o = simulate(head_on(v0, 0.0, tc / n_restitution, stepper, phase),
                                       n_restitution + n_restitution / 4);
            REQUIRE(o.c.separated);
            CAPTURE(phase, n_restitution, o.e);
            CHECK(std::abs(o.e - 1) < 1e-4);
          }
      }
    }
  }
}

// contact.normal = "hooke": m_eff delta'' = -Kn delta is a half period of the oscillator of
// omega = sqrt(Kn / m_eff), so delta_max = v0 / omega and t_c = pi / omega at every v0 (exact).
TEST_CASE("Elastic head-on Hooke impact: delta_max = v0 / omega and t_c = pi / omega (0.5%), "
          "restitution 1 (1e-4), energy (1/2) Kn delta^2, at 2000 steps per contact (verlet)",
          "[two_disk][normal][hooke]") {
  const double omega = std::sqrt(kKn / kMeff);
  for (const double v0 : {0.5, 2.0, 10.0}) {
    DYNAMIC_SECTION("v0 = " << v0) {
      const double tc = M_PI / omega, dmax = v0 / omega, dt = tc / 2000;
      for (const double phase : kPhases) {
        TwoDisk p = head_on(v0, 0.0, dt, "verlet", phase);
        p.normal = "hooke";
        const Outcome o = simulate(p, 100000);
        CAPTURE(phase);
        REQUIRE(o.c.separated);
        CHECK(o.c.max_overlap == Approx(dmax).epsilon(5e-3));
        CHECK(o.c.t_end - o.c.t_start == Approx(tc).epsilon(5e-3));
        CHECK(std::abs(o.e - 1) < 1e-4);
      }
      // The law's energy through the model: kinetic + (1/2) Kn delta^2 is conserved through the
      // contact to 1e-5 (verlet's energy error at 2000 steps per contact; a wrong potential,
      // (2/5) Kn delta^2, would change it by 10% of the impact energy at the deepest point).
      TwoDisk p = head_on(v0, 0.0, dt, "verlet", 0.5);
      p.normal = "hooke";
      Simulation sim = granudiff::build_simulation(p.scene());
      const auto energy = [](const Simulation& s) {
        return 0.5 * s.state.velocity.matrix().squaredNorm() + s.model->elastic_energy(s.state);
      };
      const double e0 = energy(sim);
      double worst = 0;
      granudiff::test::collide(sim, 100000, [&](const Simulation& s) {
        worst = std::max(worst, std::abs(energy(s) / e0 - 1));
      });
      CHECK(worst < 1e-5);
    }
  }
}

TEST_CASE("Elastic head-on Hertz impact with non-symplectic steppers: |e - 1| falls at least as "
          "dt^(collision order) over 2000 to 16000 steps per contact (fitted slope >= order - 0.3)",
          "[two_disk][normal][elastic]") {
  // Non-symplectic steppers keep a smooth O(dt^p) energy error after the contact (explicit
  // Euler: e - 1 = 5.568 / N, see restitution_steps). Symplectic ones are exempt: their smooth
  // error cancels and what remains depends on where onset and release fall in a step, with no
  // power law per impact (test_conservation). Largest |e - 1| over the onset phases, v0 = 2;
  // values below 1e-10, ten times the rounding scatter (arkode: 5e-12 .. 3e-11 at every N here),
  // carry no slope. Measured: euler 2.79e-3 .. 3.48e-4, slope 1.00; heun 4.1e-9, 6.1e-10 (then
  // rounding), slope 2.7, faster than its order 2 (slopes 3 to 4.4 at larger dt in
  // test_deterministic_orders), which the lower bound allows; arkode at rounding throughout.
  const std::vector<int> steps = {2000, 4000, 8000, 16000};
  const double v0 = 2.0, tc = hertz_contact_time(v0);
  for (const auto& stepper : granudiff::test::steppers_under_test()) {
    const auto& tr = granudiff::test::traits(stepper);
    if (tr.symplectic) continue;
    DYNAMIC_SECTION(stepper) {
      std::vector<double> worst, fit_dt, fit_worst;
      for (const int n : steps) {
        double w = 0;
        for (const double phase : kPhases) {
          const Outcome o = simulate(head_on(v0, 0.0, tc / n, stepper, phase), n + n / 4);
          REQUIRE(o.c.separated);
          w = std::max(w, std::abs(o.e - 1));
        }
        worst.push_back(w);
        if (w > 1e-10) fit_dt.push_back(tc / n), fit_worst.push_back(w);
      }
      CAPTURE(worst, tr.collision_order());
      if (fit_dt.size() >= 2) {
        const double slope = loglog_slope(fit_dt, fit_worst);
        CAPTURE(slope);
        CHECK(slope >= tr.collision_order() - 0.3);
      }
    }
  }
}

TEST_CASE("Damped-impact reference ODE (rk8pd with rtol 1e-12) reproduces tabulated "
          "restitutions (1e-5) clamped and unclamped",
          "[two_disk][normal][damped][reference]") {
  // A check of the reference solver. The clamped values are this model's; the unclamped ones
  // (attractive end phase allowed) differ visibly at large gamma_n.
  struct Row {
    double gamma_n, v0, e_clamped, e_unclamped;
  };
  const Row rows[] = {{1, 0.5, 0.977066, 0.976631},  {1, 2, 0.982524, 0.982249},
                      {5, 0.5, 0.893413, 0.887422},  {5, 2, 0.917565, 0.913722},
                      {20, 0.5, 0.654799, 0.606032}, {20, 2, 0.721426, 0.688560}};
  for (const Row& r : rows) {
    CAPTURE(r.gamma_n, r.v0);
    CHECK(std::abs(reference_restitution(r.v0, r.gamma_n, true) - r.e_clamped) < 1e-5);
    CHECK(std::abs(reference_restitution(r.v0, r.gamma_n, false) - r.e_unclamped) < 1e-5);
  }
  // Elastic limit: e = 1 to the solver's accuracy.
  CHECK(std::abs(reference_restitution(2.0, 0.0, true) - 1) < 1e-9);
}

TEST_CASE("Damped head-on impact: restitution against the clamped ODE reference (0.5%) - "
          "distinct from the unclamped one - e < 1 and decreasing in gamma_n",
          "[two_disk][normal][damped]") {
  for (const auto& stepper : granudiff::test::steppers_under_test()) {
    for (const double v0 : {0.5, 2.0}) {
      DYNAMIC_SECTION(stepper << ", v0 = " << v0) {
        const double dt = hertz_contact_time(v0) / 2000;
        double e_previous = 1;
        for (const double gamma_n : {1.0, 5.0, 20.0}) {
          const double e_ref = reference_restitution(v0, gamma_n, true);
          const double e_unclamped = reference_restitution(v0, gamma_n, false);
          double e_max = 0;
          for (const double phase : kPhases) {
            const Outcome o = simulate(head_on(v0, gamma_n, dt, stepper, phase), 100000);
            REQUIRE(o.c.separated);
            CAPTURE(gamma_n, phase, e_ref, e_unclamped, o.e);
            CHECK(o.e == Approx(e_ref).epsilon(5e-3));
            // A dropped clamp would land on the unclamped value, 7% (v0 = 0.5) and 5% (v0 = 2)
            // below at gamma_n = 20: far outside the 0.5% tolerance.
            if (gamma_n == 20.0) CHECK(o.e / e_unclamped - 1 > 0.04);
            e_max = std::max(e_max, o.e);
          }
          // The seed's printed -gamma_n |v_n| n would give e = 1 exactly (time-symmetric).
          CHECK(e_max < e_previous);
          e_previous = e_max;
        }
      }
    }
  }
}
