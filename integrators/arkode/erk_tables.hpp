#pragma once
// The ERK tables behind integrator.table (src/scene/stepper_params.hpp lists their names):
// each name's SUNDIALS table and its order (README "Steppers").
#include <arkode/arkode_erkstep.h>

#include <string>

namespace granudiff::arkode {

struct ErkTable {
  const char* name;
  ARKODE_ERKTableID id;
  int order;
};

// The table of a name in kArkodeTableNames; std::logic_error for any other name (the scene
// reader has refused it by then).
const ErkTable& erk_table(const std::string& name);

} // namespace granudiff::arkode
