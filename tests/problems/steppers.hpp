#pragma once
// The steppers every verification test runs with, and what each test may expect of them.
//
// steppers_under_test(): all registered steppers, so that a new stepper is covered by the whole
// suite the moment it is registered. traits(name): the stepper's row below; a registered stepper
// without a row FAILs every test that asks for it (it cannot skip the suite silently).
//
// A row states, from the stepper's header (integrators/*.hpp) and derived here:
//  - order: global order of the deterministic scheme for smooth forces (for arkode the default
//    table's order). Through a Hertz contact F ~ delta^{3/2} ~ tau^{3/2}: every step integrates
//    this with an O(dt^{5/2}) quadrature error, so two-disk collision errors converge at
//    min(order, 5/2) at best (collision_order()).
//  - symplectic: without agitation, a symplectic and time-symmetric scheme (velocity Verlet;
//    baoab and gjf are Verlet bit for bit there). Then the angular momentum, a quadratic
//    invariant of the pair forces, is conserved to rounding (with lever arms R - delta/2, see
//    models/contact_geometry.hpp), and elastic energy errors do not drift. Runge-Kutta and Euler
//    schemes conserve linear invariants (momentum) exactly, quadratic ones to truncation error.
//  - decay, kick_scale: the scheme's one-step map for a free disk (F = 0) in each velocity
//    component, v' = decay(gamma h) v + kick_scale(gamma h) sqrt(Gamma h) R_c / m, R the step's
//    unit kick (models/agitation.hpp); nullptr when not known. From it: the stationary
//    <v^2> = kick_scale^2 Gamma h / (m^2 (1 - decay^2)) (both components), and the velocity
//    after one step from v = 0, a pure kick of scale kick_scale.
// The free-disk maps, from each header's scheme with F = 0 (per component, g = gamma h,
// xi = sqrt(Gamma h) R_c / m):
//  verlet: v' = e^{-g} v + xi (apply_agitation after the force-free half kicks).
//  euler:  v' = v - g v + xi = (1 - g) v + xi.
//  heun:   predictor v~ = (1 - g) v + xi; corrector v' = v - (g/2)(v + v~) + xi
//          = (1 - g + g^2/2) v + (1 - g/2) xi.
//  baoab:  B = identity, O: v' = e^{-g} v + c xi, c^2 = (1 - e^{-2g}) / (2g), B = identity.
//  gjf:    v' = a v + b xi, a = (1 - g/2)/(1 + g/2), b = 1/(1 + g/2) (beta = m xi).
// Their stationary <v^2> = s^2 Gamma h / (m^2 (1 - rho^2)) in closed form (checked against the
// steppers' documented values in test_free_disks): verlet Gamma h / (m^2 (1 - e^{-2g})); euler
// Gamma / (gamma m^2 (2 - g)); heun (Gamma / (2 gamma m^2)) (2 - g) / (2 - g + g^2/2); baoab
// and gjf exactly the continuum Gamma / (2 gamma m^2).
//  - linear_step: the scheme's one step on the linear Langevin problem m dv = -k x dt - m gamma v
//    dt + kick, per component (x, v) -> (x', v') with the step's velocity kick xi, written out
//    from the stepper's header independently of its code (test_stochastic_orders takes the
//    exact discrete stationary moments from it).
//  - weak: the expected weak orders of test_stochastic_orders (free disk <v^2>, <v(0) v(t)>, D;
//    harmonic trap <x^2>, <v^2>; 0 = exact at every h).
//  - tangential: the deterministic order on oblique frictional impacts without damping
//    (test_stepper_deterministic): asserted as order +- 0.3, or as a lower bound (at_least), or
//    not at all (order 0, with the reason); `asymptotic`: the order is reached only at small
//    steps, and asserted in the sticking impact over the test's asymptotic steps (the sliding
//    impact then only has to converge, with the reason).
#include "integrators/arkode/arkode_erk.hpp"
#include "integrators/stepper.hpp"
#include "src/scene/scene.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace granudiff::test {

struct LinearProblem {
  double h, k, m, gamma; // step, trap constant (0: free), mass, damping rate
};

// An observable whose continuum error is below the statistics of test_stochastic_orders: only
// its exact discrete value is checked there (the row says why in `unresolved`).
constexpr int kWeakUnresolved = -1;

struct WeakOrders {
  int v2, corr, diffusion;     // free disk
  int x2_trap, v2_trap;        // harmonic trap
  const char* unresolved = ""; // why an order is kWeakUnresolved
};

struct TangentialOrder {
  double order = 0;        // 0: not asserted (reason)
  bool at_least = false;   // a lower bound: slope >= order
  const char* reason = ""; // why not asserted (for `asymptotic`: in the sliding impact)
  bool asymptotic = false; // asserted over the asymptotic steps, sticking impact only
};

struct StepperTraits {
  std::string name;
  double order;    // deterministic, smooth forces
  bool symplectic; // angular momentum exact to rounding, no energy drift
  double (*decay)(double gamma_h) = nullptr;
  double (*kick_scale)(double gamma_h) = nullptr;
  const char* free_disk_unknown = ""; // why decay / kick_scale are unknown (WARNed)
  std::array<double, 2> (*linear_step)(double x, double v, double xi,
                                       const LinearProblem&) = nullptr;
  WeakOrders weak{};
  TangentialOrder tangential{};

  // Order of the errors of a two-disk collision (the Hertz tau^{3/2} caps it at 5/2).
  double collision_order() const { return std::min(order, 2.5); }
  bool free_disk_known() const { return decay && kick_scale; }
  // Stationary <v^2> (both components) of a free disk under this scheme.
  double free_v2(double Gamma, double gamma, double m, double h) const {
    const double rho = decay(gamma * h), s = kick_scale(gamma * h);
    return s * s * Gamma * h / (m * m * (1 - rho * rho));
  }
};

using Step = std::array<double, 2>;

// The linear one-step maps (F = -k x), from each header's scheme.
inline Step verlet_step(double x, double v, double xi, const LinearProblem& q) {
  const double h = q.h;
  const auto F = [&](double y) { return -q.k * y; };
  const double vh = v + h / 2 * F(x) / q.m, x1 = x + h * vh, v1 = vh + h / 2 * F(x1) / q.m;
  return {x1, std::exp(-q.gamma * h) * v1 + xi};
}
inline Step euler_step(double x, double v, double xi, const LinearProblem& q) {
  return {x + q.h * v, v + q.h * (-q.k * x / q.m - q.gamma * v) + xi};
}
inline Step heun_step(double x, double v, double xi, const LinearProblem& q) {
  const double h = q.h;
  const auto a = [&](double y, double u) { return -q.k * y / q.m - q.gamma * u; };
  const double xp = x + h * v, vp = v + h * a(x, v) + xi;
  return {x + h / 2 * (v + vp), v + h / 2 * (a(x, v) + a(xp, vp)) + xi};
}
inline Step baoab_step(double x, double v, double xi, const LinearProblem& q) {
  const double h = q.h, g = q.gamma;
  const auto F = [&](double y) { return -q.k * y; };
  const double c = std::sqrt(-std::expm1(-2 * g * h) / (2 * g * h));
  const double vb = v + h / 2 * F(x) / q.m, x1 = x + h / 2 * vb;
  const double vo = std::exp(-g * h) * vb + c * xi, x2 = x1 + h / 2 * vo;
  return {x2, vo + h / 2 * F(x2) / q.m};
}
inline Step gjf_step(double x, double v, double xi, const LinearProblem& q) {
  const double h = q.h, m = q.m, g = q.gamma;
  const auto F = [&](double y) { return -q.k * y; };
  const double a = (1 - g * h / 2) / (1 + g * h / 2), b = 1 / (1 + g * h / 2);
  const double beta = m * xi; // the impulse of the step
  const double x1 = x + b * h * v + b * h * h / (2 * m) * F(x) + b * h / (2 * m) * beta;
  return {x1, a * v + h / (2 * m) * (a * F(x) + F(x1)) + b / m * beta};
}
// arkode, lie splitting: one ERK step of the linear ODE, then the whole kick. The ERK step is
// the table's stability polynomial P(hA), here exp(hA) (dormand-prince: |P(z) - e^z| ~ |z|^6 /
// 600, a relative 1e-6 at |hA| = 0.3, below the tests' standard errors).
inline Step arkode_lie_step(double x, double v, double xi, const LinearProblem& q) {
  const double h = q.h, w2 = q.k / q.m, g = q.gamma;
  // exp(hA), A = [[0, 1], [-w2, -g]], by scaling and squaring of a Taylor series.
  double e[2][2] = {{1, 0}, {0, 1}}, t[2][2] = {{1, 0}, {0, 1}};
  const int squarings = 10;
  const double s = h / (1 << squarings), a[2][2] = {{0, s}, {-w2 * s, -g * s}};
  for (int j = 1; j <= 16; ++j) {
    double n[2][2];
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 2; ++c)
        n[r][c] = (t[r][0] * a[0][c] + t[r][1] * a[1][c]) / j;
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 2; ++c)
        t[r][c] = n[r][c], e[r][c] += n[r][c];
  }
  for (int j = 0; j < squarings; ++j) {
    double n[2][2];
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 2; ++c)
        n[r][c] = e[r][0] * e[0][c] + e[r][1] * e[1][c];
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 2; ++c)
        e[r][c] = n[r][c];
  }
  return {e[0][0] * x + e[0][1] * v, e[1][0] * x + e[1][1] * v + xi};
}

// One row per stepper (also rows for steppers not registered in this build).
inline const std::vector<StepperTraits>& stepper_traits_table() {
  // verlet, baoab and gjf (Verlet bit for bit without agitation): the slip rate from half-step
  // velocities makes them first order asymptotically. Measured (test_stepper_deterministic):
  // sticking local slopes 1.9 over dt = 2.56e-4 .. 3.2e-5, falling to 0.96 .. 1.00 over
  // dt = 2e-6 .. 2.5e-7 (asserted there); sliding slopes erratic (6.8 .. 0.9) down to the
  // reference's floor (~1e-9) at dt ~ 4e-6.
  static const TangentialOrder kHalfStep{
      1, false,
      "sliding: errors erratic (pre-asymptotic slopes 6.8 .. 0.9) down to the reference's floor: "
      "only convergence is asserted",
      true};
  static const std::vector<StepperTraits> rows = {
      // verlet: the kick after an exact decay biases <v^2> by ~gamma h (agitation.hpp free_v2)
      // and D by (gamma h / (1 - exp(-gamma h)))^2.
      {"verlet",
       2,
       true,
       [](double g) { return std::exp(-g); },
       [](double) { return 1.0; },
       "",
       verlet_step,
       {1, 1, 1, 1, 1},
       kHalfStep},
      {"euler",
       1,
       false,
       [](double g) { return 1 - g; },
       [](double) { return 1.0; },
       "",
       euler_step,
       {1, 1, 0, 1, 1},
       {1, false}},
      {"heun",
       2,
       false,
       [](double g) { return 1 - g + g * g / 2; },
       [](double g) { return 1 - g / 2; },
       "",
       heun_step,
       {2, 2, 0, 2, 2},
       {1.7, true}},
      // BAOAB: O is the exact OU step; D (gamma h / 2) coth(gamma h / 2); trap <x^2> exact,
      // <v^2> (1 - (omega h)^2 / 4).
      {"baoab",
       2,
       true,
       [](double g) { return std::exp(-g); },
       [](double g) { return std::sqrt(-std::expm1(-2 * g) / (2 * g)); },
       "",
       baoab_step,
       {0, 0, 2, 0, 2},
       kHalfStep},
      // G-JF: v decays by a = (1 - gamma h/2)/(1 + gamma h/2) per step; D and trap <x^2> exact.
      {"gjf",
       2,
       true,
       [](double g) { return (1 - g / 2) / (1 + g / 2); },
       [](double g) { return 1 / (1 + g / 2); },
       "",
       gjf_step,
       {0, 2, 0, 0, 2},
       kHalfStep},
      // SUNDIALS ERK, fixed step: the order of the default integrator.table (dormand-prince, 5),
      // which the tests use. Not symplectic. In two-disk scenes it restarts at contact onset,
      // release and clamp (root finding), so its collisions converge as dt^{5/2}. Free disk with
      // the default lie splitting: one ERK step of v' = -gamma v, then the full kick, so the decay
      // is the table's stability polynomial R(-gamma h) = exp(-gamma h) + O((gamma h)^6) (a
      // relative 5e-6 in <v^2> at gamma h = 0.5, far below the tests' standard errors).
      // Weak order 1 with the default lie splitting (the kick after the ERK step, like verlet's
      // after its decay) for <v^2> and the correlation, free and trapped. D is exact: the ERK
      // flow moves x by (1 - e^{-g}) / gamma per unit v, so a kick's total displacement is
      // xi / gamma. Trap <x^2>: error -(1.04e-7 .. 2.7e-5) at h = 0.05 .. 0.2 (order 4, exact
      // discrete map), below the test's 1e-4 .. 3e-4 standard errors. Tangential order: root
      // restarts, the Hertz tau^{3/2} caps it at 5/2 (measured 2.1 sticking, 3.0 sliding).
      {"arkode",
       static_cast<double>(arkode_table_order(StepperOptions{}.table)),
       false,
       [](double g) { return std::exp(-g); },
       [](double) { return 1.0; },
       "",
       arkode_lie_step,
       {1, 1, 0, kWeakUnresolved, 1,
        "trap <x^2> error O(h^4), at most 2.7e-5, below the standard errors (1e-4)"},
       {1.7, true}},
  };
  return rows;
}

inline const StepperTraits& traits(const std::string& name) {
  for (const auto& row : stepper_traits_table())
    if (row.name == name) return row;
  FAIL("stepper \"" << name << "\" is registered but has no row in tests/problems/steppers.hpp: "
                    << "state its order, symplecticity and free-disk map there");
  static const StepperTraits none{};
  return none; // not reached: FAIL throws
}

// All registered steppers; FAILs the calling test if one of them has no row.
inline const std::vector<std::string>& steppers_under_test() {
  for (const auto& name : stepper_names())
    traits(name);
  return stepper_names();
}

} // namespace granudiff::test
