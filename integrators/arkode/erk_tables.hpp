#pragma once
// The ERK tables behind integrator.table (src/scene/stepper_params.hpp lists their names):
// each kind's SUNDIALS table and its order (README "Steppers").
#include <arkode/arkode_erkstep.h>

#include "src/scene/stepper_params.hpp"

namespace granudiff::arkode {

struct ErkTable {
  ARKODE_ERKTableID id;
  int order;
};

// The SUNDIALS table of an integrator.table and its order.
ErkTable erk_table(ErkTableKind kind);

} // namespace granudiff::arkode
