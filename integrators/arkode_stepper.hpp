#pragma once
// The ARKODE stepper as the registry sees it (its implementation, the only SUNDIALS code, is
// integrators/arkode/; README "Steppers", "ARKODE in detail").
#include "integrators/stepper.hpp"

#include <memory>
#include <string>

namespace granudiff {

// The order of an integrator.table.
int arkode_table_order(ErkTableKind table);

// The stepper "arkode" for `options`.
std::unique_ptr<Stepper> make_arkode_stepper(const StepperOptions& options);

} // namespace granudiff
