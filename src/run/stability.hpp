#pragma once
// The run-time stability check (exit status 3, README "Running a scene"). A run is unstable when
//  - a position, velocity or spin is not finite;
//  - an overlap met by any force evaluation since the last check exceeds 0.2 (R_i + R_j), beyond
//    which the Hertz contact means nothing; or
//  - the model has no energy input (no agitation, Model::agitation(): no kicks, only
//    dissipation) and its total energy, kinetic + rotational + elastic (Model::elastic_energy),
//    exceeds kEnergyGrowth times its value at the start (integrators/stability_limits.hpp): a
//    stable stepper only oscillates, boundedly, around a non-increasing energy.
// The message names the disks involved and their speeds, says whether the cause is physical (an
// impact whose Hertz overlap passes 0.2 (R_i + R_j) at any dt: raise Kn or lower the speed) or
// numerical, and then suggests a dt: kSuggestedFraction x the stepper's measured limit x the
// Hertz collision time at the largest relative speed seen (twice the largest disk speed of any
// check that passed, or the impact as deep as the deepest standing overlap), lowered by the
// linear damping factor sqrt(1 + zeta^2) - zeta (integrators/stability_limits.hpp). It reads
// only the simulation: the model, the state, and the stepper's options (Simulation::integrator).
#include "src/run/simulation.hpp"

#include <cstdint>

namespace granudiff {

class StabilityGuard {
public:
  // Takes the reference energy and speed from the simulation's current state (the run's start;
  // on a resume, `reference_energy` from the checkpoint when >= 0).
  explicit StabilityGuard(const Simulation& sim, double reference_energy = -1);
  // Throws UnstableRun naming `step`, the disks, their speeds and a suggested dt.
  void check(const Simulation& sim, std::int64_t step);
  double reference_energy() const { return reference_energy_; }
  bool conservative() const { return conservative_; }

private:
  void note_speeds(const Simulation& sim);
  bool conservative_;
  double reference_energy_ = 0;
  double fastest_ = 0; // largest disk speed at a passing check
};

// Kinetic + rotational + elastic (normal and tangential) energy of the whole system.
double total_energy(const Simulation& sim);

} // namespace granudiff
