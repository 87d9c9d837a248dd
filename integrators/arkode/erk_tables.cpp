#include "integrators/arkode/erk_tables.hpp"

#include "src/scene/stepper_params.hpp"

#include <stdexcept>

namespace granudiff::arkode {

// Every table here ends at c = 1 or is immune; all run with the postprocess hook, which is
// what makes SUNDIALS 6.4 recompute f(t_{n+1}, y_{n+1}) instead of reusing a wrong stage.
ErkTable erk_table(ErkTableKind kind) {
  switch (kind) {
  case ErkTableKind::heun_euler:
    return {ARKODE_HEUN_EULER_2_1_2, 2};
  case ErkTableKind::bogacki_shampine:
    return {ARKODE_BOGACKI_SHAMPINE_4_2_3, 3};
  case ErkTableKind::dormand_prince:
    return {ARKODE_DORMAND_PRINCE_7_4_5, 5};
  case ErkTableKind::verner:
    return {ARKODE_VERNER_8_5_6, 6}; // Verner 6(5), 8 stages
  case ErkTableKind::fehlberg:
    return {ARKODE_FEHLBERG_13_7_8, 8}; // Fehlberg 8(7), 13 stages
  }
  throw std::logic_error("ARKODE: a table kind without a case");
}

} // namespace granudiff::arkode

namespace granudiff {
int arkode_table_order(ErkTableKind table) {
  return arkode::erk_table(table).order;
}
} // namespace granudiff
