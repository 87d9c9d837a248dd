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
#include "integrators/arkode/arkode_erk.hpp"
#include "integrators/stepper.hpp"
#include "src/scene/scene.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace granudiff::test {

struct StepperTraits {
  std::string name;
  double order;    // deterministic, smooth forces
  bool symplectic; // angular momentum exact to rounding, no energy drift
  double (*decay)(double gamma_h) = nullptr;
  double (*kick_scale)(double gamma_h) = nullptr;
  const char* free_disk_unknown = ""; // why decay / kick_scale are unknown (WARNed)

  // Order of the errors of a two-disk collision (the Hertz tau^{3/2} caps it at 5/2).
  double collision_order() const { return std::min(order, 2.5); }
  bool free_disk_known() const { return decay && kick_scale; }
  // Stationary <v^2> (both components) of a free disk under this scheme.
  double free_v2(double Gamma, double gamma, double m, double h) const {
    const double rho = decay(gamma * h), s = kick_scale(gamma * h);
    return s * s * Gamma * h / (m * m * (1 - rho * rho));
  }
};

// One row per stepper (also rows for steppers not registered in this build).
inline const std::vector<StepperTraits>& stepper_traits_table() {
  static const std::vector<StepperTraits> rows = {
      {"verlet", 2, true, [](double g) { return std::exp(-g); }, [](double) { return 1.0; }},
      {"euler", 1, false, [](double g) { return 1 - g; }, [](double) { return 1.0; }},
      {"heun", 2, false, [](double g) { return 1 - g + g * g / 2; },
       [](double g) { return 1 - g / 2; }},
      {"baoab", 2, true, [](double g) { return std::exp(-g); },
       [](double g) { return std::sqrt(-std::expm1(-2 * g) / (2 * g)); }},
      {"gjf", 2, true, [](double g) { return (1 - g / 2) / (1 + g / 2); },
       [](double g) { return 1 / (1 + g / 2); }},
      // SUNDIALS ERK, fixed step: the order of the default integrator.table (dormand-prince, 5),
      // which the tests use. Not symplectic. In two-disk scenes it restarts at contact onset,
      // release and clamp (root finding), so its collisions converge as dt^{5/2}. Free disk with
      // the default lie splitting: one ERK step of v' = -gamma v, then the full kick, so the decay
      // is the table's stability polynomial R(-gamma h) = exp(-gamma h) + O((gamma h)^6) (a
      // relative 5e-6 in <v^2> at gamma h = 0.5, far below the tests' standard errors).
      {"arkode", static_cast<double>(arkode_table_order(StepperOptions{}.table)), false,
       [](double g) { return std::exp(-g); }, [](double) { return 1.0; }},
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
