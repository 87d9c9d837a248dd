// Oblique two-disk impacts with friction: small disk i = 0 (R = 0.5) against large disk j = 1
// (R = 0.7), m = 1, Kn = 2e5, open box. Checked against the rigid-impulse limit (gross sliding),
// the Maw-Barber-Fawcett onset of gross sliding, the exact no-slip solution at Kt/Kn = 1/3 and an
// independent ODE solution at Kt = Kn, plus the Coulomb cap at every step.
//
// Conventions: n = (x_i - x_j)/|x_i - x_j|, t = z x n = (-n_y, n_x), spins counter-clockwise
// positive, v_n = (v_i - v_j).n < 0 on approach, slip velocity
// v_ct = (v_i - v_j).t - (R_i w_i + R_j w_j); the impulse on i is J_n n + J_t t, on j the opposite.
//
// Rigid-impulse limit, disks (I = m R^2/2), m_eff = m_i m_j/(m_i + m_j) = 1/2:
//   J_n = (1 + e) m_eff |v_n|;  v_ct changes by J_t (1/m_i + 1/m_j + R_i^2/I_i + R_j^2/I_j)
//   = 3 J_t/m_eff. Gross sliding (|v_ct| > 3 mu (1 + e) |v_n|): J_t = -mu J_n sgn(v_ct),
//   delta(v_i.t) = J_t/m_i, delta w_i = -2 J_t/(m_i R_i), delta w_j = -2 J_t/(m_j R_j),
//   v_ct' = v_ct - 3 mu (1 + e) |v_n| sgn(v_ct).
// A finite contact turns the line of centres by about (v_i - v_j).t t_c/(R_i + R_j); at
// |v_n| = 0.01 (t_c ~ 0.046) that is ~1e-3 rad, so the rigid formulas hold to ~1e-3 there.
// The measurements are taken in the frame of the mean line of centres (bisector of n at first
// contact and n after separation), where the normal impulse has no first-order t component
// (in the fixed frame of first contact delta(v_i.t) would be off by ~0.45% at |v_ct| = 2 |v_n|).
#include "tests/problems/steppers.hpp"
#include "tests/problems/two_disk.hpp"

#include <catch2/catch.hpp>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>

using namespace granudiff;
using namespace granudiff::test;

namespace {

constexpr double kRi = 0.5, kRj = 0.7, kMass = 1.0, kMeff = 0.5;

struct Impact {
  double vn = 0.01;     // |v_n| before contact
  double vt_rel = 0.02; // (v_i - v_j).t before contact (relative translation)
  double wi = 0, wj = 0;
  double mu = 0.1, kt = 2e5, gamma_n = 0;
  double dt = 2e-5;
  double t_touch = 0.05; // free flight before the first contact
};

struct Outcome {
  double vn, vct;       // before, in the mean frame (vn > 0 is |v_n|)
  double e;             // -v_n'/v_n
  double dwi, dwj, dvt; // spin changes, change of v_i along t
  double vct_after;     // v_ct'
  double turn;          // angle between n at contact and after separation
  double history_after; // state.history[0] after separation
  Collision collision;
};

// Slip velocity of i relative to j along t from the full radii (disks apart).
double slip(const State& s, double tx, double ty) {
  const double dvx = s.velocity(0, 0) - s.velocity(0, 1);
  const double dvy = s.velocity(1, 0) - s.velocity(1, 1);
  return dvx * tx + dvy * ty - (kRi * s.omega[0] + kRj * s.omega[1]);
}

// Places the disks so that they touch exactly at t_touch with the line of centres along +x
// (free flight is exact for any stepper that is exact at zero force): disk j centred at
// (10, 10), disk i on its +x side, zero total momentum. Then collides and measures.
Outcome run_impact(const Impact& im, const std::string& stepper,
                   const std::function<void(const Simulation&)>& each_step = {}) {
  TwoDisk p;
  p.kn = 2e5;
  p.kt = im.kt;
  p.mu = im.mu;
  p.gamma_n = im.gamma_n;
  p.r_small = kRi;
  p.r_large = kRj;
  p.stepper = stepper;
  p.dt = im.dt;
  const double ux = -im.vn, uy = im.vt_rel;                               // v_i - v_j
  const double px = (kRi + kRj) - ux * im.t_touch, py = -uy * im.t_touch; // x_i - x_j at t = 0
  const double cx = 10.0 + 0.5 * (kRi + kRj), cy = 10.0;
  p.x0 = {cx + 0.5 * px, cy + 0.5 * py};
  p.x1 = {cx - 0.5 * px, cy - 0.5 * py};
  p.v0 = {0.5 * ux, 0.5 * uy};
  p.v1 = {-0.5 * ux, -0.5 * uy};
  p.w0 = im.wi;
  p.w1 = im.wj;
  Simulation sim = build_simulation(p.scene());
  const State before = sim.state;

  Outcome o;
  o.collision = collide(sim, 20 * static_cast<long>(im.t_touch / im.dt) + 400000, each_step);
  const State& after = sim.state;
  // n after separation, then the mean frame.
  double ex = after.position(0, 0) - after.position(0, 1);
  double ey = after.position(1, 0) - after.position(1, 1);
  const double er = std::hypot(ex, ey);
  ex /= er;
  ey /= er;
  o.turn = std::atan2(ey, ex);
  o.history_after = after.history.size() == 1 ? after.history[0] : NAN;
  double nx = 1.0 + ex, ny = ey;
  const double nr = std::hypot(nx, ny);
  nx /= nr;
  ny /= nr;
  const double tx = -ny, ty = nx;
  auto vn_of = [&](const State& s) {
    return (s.velocity(0, 0) - s.velocity(0, 1)) * nx + (s.velocity(1, 0) - s.velocity(1, 1)) * ny;
  };
  o.vn = -vn_of(before);
  o.e = vn_of(after) / o.vn;
  o.vct = slip(before, tx, ty);
  o.vct_after = slip(after, tx, ty);
  o.dwi = after.omega[0] - before.omega[0];
  o.dwj = after.omega[1] - before.omega[1];
  o.dvt = (after.velocity(0, 0) - before.velocity(0, 0)) * tx +
          (after.velocity(1, 0) - before.velocity(1, 0)) * ty;
  return o;
}

// Rigid-impulse gross-sliding values for the measured v_n, v_ct and restitution e.
struct Sliding {
  double dwi, dwj, dvt, vct_after;
};
Sliding rigid_sliding(double vn, double vct, double e, double mu) {
  const double jn = (1 + e) * kMeff * vn;
  const double jt = -mu * jn * (vct > 0 ? 1.0 : -1.0);
  return {-2 * jt / (kMass * kRi), -2 * jt / (kMass * kRj), jt / kMass, vct + 3 * jt / kMeff};
}

double rel(double measured, double reference) {
  return std::abs(measured - reference) / std::abs(reference);
}

// Largest relative deviation of the four sliding observables. v_ct' is measured relative to
// the change of v_ct, 3 mu (1 + e) |v_n|, which stays meaningful when v_ct' itself is near 0.
double sliding_deviation(const Outcome& o, double e, double mu) {
  const Sliding s = rigid_sliding(o.vn, o.vct, e, mu);
  const double dvct = std::abs(s.vct_after - o.vct);
  return std::max({rel(o.dwi, s.dwi), rel(o.dwj, s.dwj), rel(o.dvt, s.dvt),
                   std::abs(o.vct_after - s.vct_after) / dvct});
}

void check_sliding(const Outcome& o, double e, double mu, double tol) {
  const Sliding s = rigid_sliding(o.vn, o.vct, e, mu);
  CAPTURE(o.vn, o.vct, o.e, e, o.turn, o.collision.steps);
  REQUIRE(o.collision.separated);
  CHECK(rel(o.dwi, s.dwi) < tol);
  CHECK(rel(o.dwj, s.dwj) < tol);
  CHECK(rel(o.dvt, s.dvt) < tol);
  CHECK(rel(o.vct_after, s.vct_after) < tol);
}

// Independent reference for the no-slip impact (mu -> infinity), rigid geometry, full lever
// arms: m_eff delta'' = -Kn delta^{3/2}, s'' = dv_ct/dt = (3/m_eff) F_t = -(3 Kt/m_eff) delta^{1/2}
// s, from delta = 0, delta' = |v_n|, s = 0, s' = v_ct0; returns v_ct'/v_ct0. GSL rk8pd, rtol 1e-12.
double no_slip_ratio_ode(double kn, double kt, double vn) {
  struct Par {
    double kn, kt;
  } par{kn, kt};
  auto rhs = [](double, const double y[], double f[], void* params) -> int {
    const Par& q = *static_cast<const Par*>(params);
    const double d = std::max(y[0], 0.0), sd = std::sqrt(d);
    f[0] = y[1];
    f[1] = -q.kn * d * sd / kMeff;
    f[2] = y[3];
    f[3] = -3 * q.kt * sd * y[2] / kMeff;
    return GSL_SUCCESS;
  };
  gsl_odeiv2_system sys{rhs, nullptr, 4, &par};
  // Contact duration 2.94321 delta_max/|v_n| with delta_max = (5 m_eff v^2/(4 Kn))^{2/5}; integrate
  // a little past it (delta is clamped at 0, so the motion is free afterwards).
  const double dmax = std::pow(5 * kMeff * vn * vn / (4 * kn), 0.4);
  const double t_end = 1.05 * 2.94321 * dmax / vn;
  gsl_odeiv2_driver* drv =
      gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-3 * t_end, 1e-14, 1e-12);
  double y[4] = {0.0, vn, 0.0, 1.0};
  double t = 0;
  const int status = gsl_odeiv2_driver_apply(drv, &t, t_end, y);
  gsl_odeiv2_driver_free(drv);
  REQUIRE(status == GSL_SUCCESS);
  REQUIRE(y[0] < 0); // separated
  return y[3];
}

} // namespace

TEST_CASE("gross sliding at |v_n| = 0.01 matches the rigid-impulse sliding values within 0.5%",
          "[oblique]") {
  // Reference: rigid-impulse gross sliding (header); tolerance 0.5% relative on delta w_i,
  // delta w_j, delta(v_i.t) and v_ct'. mu = 0.1, Kt = Kn = 2e5, |v_ct|/|v_n| = 2 > 0.5 (sliding
  // throughout, see the onset test). Elastic cases use e = 1; the damped case the measured e
  // (there the damping force jumps to gamma_n |v_n| at contact, so the first ~1% of the contact
  // sticks: ~0.2% less tangential impulse than mu J_n).
  struct Case {
    const char* name;
    double vt_rel, wi, wj, gamma_n;
  };
  // Slip via translation; via spins with negative v_ct (v_ct = 0.004 - (0.5*0.028 + 0.7*0.0143)
  // = -0.02); damped.
  const Case cases[] = {{"translation, v_ct > 0, elastic", 0.02, 0, 0, 0},
                        {"spins, v_ct < 0, elastic", 0.004, 0.028, 0.0142857142857142857, 0},
                        {"translation, v_ct > 0, gamma_n = 5", 0.02, 0, 0, 5}};
  for (const auto& stepper : steppers_under_test()) {
    for (const Case& c : cases) {
      DYNAMIC_SECTION(stepper << ": " << c.name) {
        Impact im;
        im.vt_rel = c.vt_rel;
        im.wi = c.wi;
        im.wj = c.wj;
        im.gamma_n = c.gamma_n;
        const Outcome o = run_impact(im, stepper);
        REQUIRE(std::abs(o.vct / o.vn) == Approx(2.0).epsilon(1e-3));
        if (c.gamma_n > 0) CHECK(o.e < 0.95); // the damping really acts
        check_sliding(o, c.gamma_n > 0 ? o.e : 1.0, im.mu, 5e-3);
      }
    }
  }
}

TEST_CASE("spin changes have the physical sign: friction opposing v_ct > 0 spins both disks "
          "counter-clockwise",
          "[oblique]") {
  // Reference: torque of the friction -mu F_n sgn(v_ct) t applied at the contact point gives
  // delta w_i = -2 J_t/(m R_i) and delta w_j = -2 J_t/(m R_j), both > 0 for v_ct > 0 (J_t < 0),
  // both < 0 for v_ct < 0, and |v_ct| decreases. Exact sign test.
  for (const auto& stepper : steppers_under_test()) {
    for (double sign : {1.0, -1.0}) {
      DYNAMIC_SECTION(stepper << ": sgn(v_ct) = " << sign) {
        Impact im;
        im.vt_rel = 0.02 * sign;
        const Outcome o = run_impact(im, stepper);
        CAPTURE(o.dwi, o.dwj, o.dvt, o.vct, o.vct_after);
        CHECK(o.dwi * sign > 0);
        CHECK(o.dwj * sign > 0);
        CHECK(o.dvt * sign < 0);
        CHECK(std::abs(o.vct_after) < std::abs(o.vct));
        CHECK(o.vct_after * sign > 0); // still sliding the same way (gross sliding)
      }
    }
  }
}

TEST_CASE("onset of gross sliding at |v_ct|/|v_n| = 0.50 (Maw-Barber-Fawcett): sliding values "
          "hold within 0.5% at 0.6 and fail by > 2% at 0.4",
          "[oblique]") {
  // Reference: for F_t = -Kt delta^{1/2} s (displacement history), gross sliding throughout the
  // contact holds for psi_1 >= 4 chi - 2/3, chi = Kt/Kn, kappa = 2 Kt/(3 Kn),
  // psi_1 = kappa v_ct/(mu |v_n|): with Kt = Kn, mu = 0.1 that is |v_ct|/|v_n| >= 0.50.
  // At 0.6 the rigid sliding values hold (0.5%, v_ct' relative to the change 3 mu (1+e)|v_n|
  // because v_ct' ~ 0 there); at 0.4 the contact sticks partly, J_t < mu J_n, and the sliding
  // values miss by clearly more than 0.5% (asserted > 2%). Elastic, e = 1.
  for (const auto& stepper : steppers_under_test()) {
    DYNAMIC_SECTION(stepper) {
      Impact im;
      im.vt_rel = 0.6 * im.vn;
      const Outcome slide = run_impact(im, stepper);
      im.vt_rel = 0.4 * im.vn;
      const Outcome partial = run_impact(im, stepper);
      const double d_slide = sliding_deviation(slide, 1.0, im.mu);
      const double d_partial = sliding_deviation(partial, 1.0, im.mu);
      CAPTURE(d_slide, d_partial);
      CHECK(d_slide < 5e-3);
      CHECK(d_partial > 2e-2);
      // Partial sticking can only reduce the tangential impulse below mu J_n.
      const Sliding s = rigid_sliding(partial.vn, partial.vct, 1.0, im.mu);
      CHECK(std::abs(partial.dwi) < std::abs(s.dwi));
    }
  }
}

TEST_CASE("no-slip impact: Kt/Kn = 1/3 gives v_ct'/v_ct0 = -1 within 1e-3 and Kt = Kn matches "
          "an independent ODE (rk8pd) within 2e-3 (first-order steppers at dt/8)",
          "[oblique]") {
  // Reference: with mu -> infinity (1e6) the tangential equation s'' = -(3 Kt/m_eff) delta^{1/2} s
  // and the normal one delta'' = -(Kn/m_eff) delta^{3/2} coincide for s = (v_ct0/|v_n|) delta
  // when Kt = Kn/3, so v_ct' = -v_ct0 exactly (elastic: delta' -> -|v_n|). At Kt = Kn the ratio
  // (about +0.173) comes from the GSL solution of the same two ODEs (rigid geometry); the
  // tolerance 2e-3 covers the turn of the line of centres and the lever arms R - delta/2.
  // The model's own limit (arkode, unchanged from dt to dt/32) is v_ct'/v_ct0 + 1 = 1.0e-4; the
  // second-order steppers scatter about it by up to 3.5e-4 with the onset phase. A first-order
  // stepper adds an error proportional to dt (explicit Euler: v_ct'/v_ct0 + 1 = -1.6e-3, -1.1e-3,
  // -5.0e-4, -1.1e-4 at dt = 2e-5, dt/2, dt/4, dt/8), so it is checked at dt/8.
  for (const auto& stepper : steppers_under_test()) {
    DYNAMIC_SECTION(stepper) {
      Impact im;
      if (traits(stepper).collision_order() < 2) im.dt /= 8;
      im.mu = 1e6;
      im.vt_rel = 0.01;
      im.kt = 2e5 / 3;
      const Outcome third = run_impact(im, stepper);
      const double ratio_third = third.vct_after / third.vct;
      im.kt = 2e5;
      const Outcome equal = run_impact(im, stepper);
      const double ratio_equal = equal.vct_after / equal.vct;
      const double ode_equal = no_slip_ratio_ode(2e5, 2e5, 0.01);
      const double ode_third = no_slip_ratio_ode(2e5, 2e5 / 3, 0.01);
      CAPTURE(im.dt, ratio_third, ratio_equal, ode_equal, ode_third, third.turn, equal.turn);
      CHECK(std::abs(ode_third + 1) < 1e-9); // the ODE solver itself reproduces the exact case
      CHECK(std::abs(ratio_third + 1) < 1e-3);
      CHECK(ratio_equal > 0); // far from -1: the test discriminates Kt/Kn
      CHECK(std::abs(ratio_equal - ode_equal) < 2e-3);
    }
  }
}

TEST_CASE("Coulomb cap |F_t| <= mu F_n (relative slack 1e-12) at every step of a sliding impact "
          "with clamped F_n >= 0 and history exactly 0 after separation",
          "[oblique]") {
  // Reference: the model's law (total normal force elastic + damping clamped at >= 0, the
  // tangential force projected on mu F_n). At every step the forces are re-evaluated from the
  // state (evaluate(state, 0)); F_n = F.n and F_t = F.t on disk i. With gamma_n = 5 the end of the
  // contact has Kn delta^{3/2} - gamma_n v_n < 0, where F_n and F_t must both be exactly 0.
  for (const auto& stepper : steppers_under_test()) {
    for (double gamma_n : {0.0, 5.0}) {
      DYNAMIC_SECTION(stepper << ": gamma_n = " << gamma_n) {
        Impact im;
        im.gamma_n = gamma_n;
        long touching = 0, on_cap = 0, clamped = 0, violations = 0, negative_fn = 0;
        double worst = 0, max_history = 0;
        Forces f;
        auto each = [&](const Simulation& sim) {
          sim.model->evaluate(sim.state, 0.0, f);
          if (f.contacts == 0) return;
          ++touching;
          const State& s = sim.state;
          max_history = std::max(max_history, std::abs(s.history.at(0)));
          double nx = s.position(0, 0) - s.position(0, 1), ny = s.position(1, 0) - s.position(1, 1);
          const double r = std::hypot(nx, ny);
          nx /= r;
          ny /= r;
          const double fn = f.force(0, 0) * nx + f.force(1, 0) * ny;
          const double ft = -f.force(0, 0) * ny + f.force(1, 0) * nx;
          if (fn < 0) ++negative_fn;
          const double cap = im.mu * std::max(fn, 0.0);
          if (std::abs(ft) > cap * (1 + 1e-12)) ++violations;
          if (cap > 0) worst = std::max(worst, std::abs(ft) / cap - 1);
          if (std::abs(ft) >= cap * (1 - 1e-9)) ++on_cap;
          // Unclamped total normal force from the state, to see the clamp at work (a relative
          // margin keeps rounding at the sign change out of it).
          const double delta = kRi + kRj - r;
          const double vn = (s.velocity(0, 0) - s.velocity(0, 1)) * nx +
                            (s.velocity(1, 0) - s.velocity(1, 1)) * ny;
          const double elastic = 2e5 * delta * std::sqrt(delta), damping = -gamma_n * vn;
          if (elastic + damping < -1e-9 * (elastic + std::abs(damping))) {
            ++clamped;
            CHECK(fn == 0.0);
            CHECK(ft == 0.0);
          }
        };
        const Outcome o = run_impact(im, stepper, each);
        CAPTURE(touching, on_cap, clamped, violations, negative_fn, worst);
        REQUIRE(o.collision.separated);
        CHECK(touching > 1000);
        CHECK(violations == 0);
        CHECK(negative_fn == 0);
        CHECK(on_cap > touching * 9 / 10); // a sliding impact: the force sits on the cap
        if (gamma_n > 0) CHECK(clamped > 0);
        // collide() returns at the first step after separation.
        CHECK(max_history > 0);
        CHECK(o.history_after == 0.0);
      }
    }
  }
}
