#pragma once
// What a stepper is built from (the [integrator] section of a scene), and its reader. The keys
// are declared in stepper_options.cpp.
#include <string>

namespace granudiff {

class Reader;

struct StepperOptions {
  std::string name = "verlet";
  double dt = 5e-4;
  // arkode only
  // "lie" (the default: reproduces the defining free-disk AR(1), see
  // integrators/arkode/arkode_erk.hpp) or "strang": how the kicks are split from the ERK steps
  std::string splitting = "lie";
  std::string table = "dormand-prince";
  bool adaptive = false; // false: one fixed ERK step of dt per macro step
  double rtol = 1e-8, atol = 1e-10;
};

// Reads [integrator] (defaults recorded for every stepper) and validates it through the stepper
// registry: stepper, table and splitting names; dt, rtol, atol > 0; and the ARKODE options
// (splitting, table, adaptive, rtol, atol), when given explicitly, only with stepper "arkode".
// InputError naming the key otherwise.
StepperOptions read_stepper_options(Reader& in);

} // namespace granudiff
