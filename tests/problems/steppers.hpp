#pragma once
// The steppers every verification test runs with, and what each test may expect of them.
//
// steppers_under_test(): all registered steppers (stepper_names()), so that a new stepper is
// covered by the whole suite the moment it is registered. traits(name): what the stepper claims
// (its registry row, integrators/stepper_traits.hpp: order, symplecticity, weak, tangential and
// collision orders) together with this file's references for it, written out from the stepper's
// header independently of its code (references(kind), a switch: a new StepperKind without a case
// is a compiler warning, and FAILs every test that asks for it):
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

using Step = std::array<double, 2>;

// This file's references for one stepper.
struct References {
  double (*decay)(double gamma_h) = nullptr;
  double (*kick_scale)(double gamma_h) = nullptr;
  const char* free_disk_unknown = ""; // why decay / kick_scale are unknown (WARNed)
  Step (*linear_step)(double x, double v, double xi, const LinearProblem&) = nullptr;
};

struct TestedStepper {
  std::string name;
  double order;    // deterministic, smooth forces
  bool symplectic; // angular momentum exact to rounding, no energy drift
  double (*decay)(double gamma_h) = nullptr;
  double (*kick_scale)(double gamma_h) = nullptr;
  const char* free_disk_unknown = "";
  Step (*linear_step)(double x, double v, double xi, const LinearProblem&) = nullptr;
  WeakOrders weak{};
  TangentialOrder tangential{};
  CollisionOrders collision{};

  // Order of the errors of a two-disk collision (the Hertz tau^{3/2} caps it at 5/2).
  double collision_order() const { return std::min(order, 2.5); }
  bool free_disk_known() const { return decay && kick_scale; }
  // Stationary <v^2> (both components) of a free disk under this scheme.
  double free_v2(double Gamma, double gamma, double m, double h) const {
    const double rho = decay(gamma * h), s = kick_scale(gamma * h);
    return s * s * Gamma * h / (m * m * (1 - rho * rho));
  }
};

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

// The references of each stepper.
inline References references(StepperKind kind) {
  switch (kind) {
  case StepperKind::verlet: // the kick after an exact decay
    return {[](double g) { return std::exp(-g); }, [](double) { return 1.0; }, "", verlet_step};
  case StepperKind::euler:
    return {[](double g) { return 1 - g; }, [](double) { return 1.0; }, "", euler_step};
  case StepperKind::heun:
    return {[](double g) { return 1 - g + g * g / 2; }, [](double g) { return 1 - g / 2; }, "",
            heun_step};
  case StepperKind::baoab: // O is the exact OU step
    return {[](double g) { return std::exp(-g); },
            [](double g) { return std::sqrt(-std::expm1(-2 * g) / (2 * g)); }, "", baoab_step};
  case StepperKind::gjf: // v decays by a = (1 - gamma h/2)/(1 + gamma h/2) per step
    return {[](double g) { return (1 - g / 2) / (1 + g / 2); },
            [](double g) { return 1 / (1 + g / 2); }, "", gjf_step};
  case StepperKind::arkode:
    // Free disk with the default lie splitting: one ERK step of v' = -gamma v, then the full
    // kick, so the decay is the table's stability polynomial R(-gamma h) = exp(-gamma h) +
    // O((gamma h)^6) (a relative 5e-6 in <v^2> at gamma h = 0.5, far below the tests' standard
    // errors).
    return {[](double g) { return std::exp(-g); }, [](double) { return 1.0; }, "", arkode_lie_step};
  }
  FAIL("stepper kind " << static_cast<int>(kind)
                       << " has no case in tests/problems/steppers.hpp references()");
  return {};
}

// One row per registered stepper.
inline const std::vector<TestedStepper>& stepper_traits_table() {
  static const std::vector<TestedStepper> rows = [] {
    std::vector<TestedStepper> out;
    for (const NamedKind<StepperKind>& row : kStepperNames) {
      const StepperTraits& t = stepper_traits(row.kind);
      const References r = references(row.kind);
      out.push_back({std::string(row.name), t.order, t.symplectic, r.decay, r.kick_scale,
                     r.free_disk_unknown, r.linear_step, t.weak, t.tangential, t.collision});
    }
    return out;
  }();
  return rows;
}

inline const TestedStepper& traits(const std::string& name) {
  const auto& rows = stepper_traits_table();
  for (const auto& row : rows)
    if (row.name == name) return row;
  FAIL("stepper \"" << name << "\" is not registered");
  return rows.front(); // not reached: FAIL throws
}

// All registered steppers; FAILs the calling test if one of them has no references.
inline const std::vector<std::string>& steppers_under_test() {
  for (const auto& name : stepper_names())
    traits(name);
  return stepper_names();
}

} // namespace granudiff::test
