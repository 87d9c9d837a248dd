#pragma once
// Where each stepper breaks, as a fraction of the contact law's collision time (README
// "Stability"; the Hertz impact and its t_c: models/normal_hertz.hpp; the factor by which
// damping lowers a limit: models/damping_linear.hpp). At the stiffest point of a Hertz impact
// the linear Verlet limit 2 / omega_max is 2 sqrt(0.8 / 1.5) / 2.943275 = 0.4963 t_c at any v0.
//
// Each stepper's largest stable dt / t_c is its registry row's stability_limit
// (integrators/stepper_traits.hpp), measured by `studies/stability/run` on repeated head-on
// two-disk impacts (periodic box), where "unstable" is exit status 3 of a run (non-finite
// values, an overlap above 20% of R_i + R_j, or the total energy of a scene without energy input
// grown past kEnergyGrowth times its start); heun's and euler's (they gain energy at every
// impact) are for the study's 3 time units (~13 impacts). The run layer suggests
// kSuggestedFraction of the limit, lowered by the damping factor (src/run/stability.cpp).
#include <cmath>

namespace granudiff {

// A scene without energy input whose total energy exceeds this factor times its starting value
// gains energy numerically (the bounded oscillation of a stable stepper stays far below it).
constexpr double kEnergyGrowth = 4.0;

// The suggestion after an unstable run: this fraction of the measured limit. At 0.5 x verlet's
// limit the energy of repeated elastic impacts random-walks by tens of per cent (the error of a
// 4-step impact depends on where in a step contact begins); at 0.25 it stays within a per cent
// (tests/test_stability.cpp).
constexpr double kSuggestedFraction = 0.25;

} // namespace granudiff
