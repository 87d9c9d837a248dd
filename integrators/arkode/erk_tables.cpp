#include "integrators/arkode/erk_tables.hpp"

#include "src/scene/stepper_params.hpp"

#include <stdexcept>

namespace granudiff::arkode {

namespace {
// Every table here ends at c = 1 or is immune; all run with the postprocess hook, which is
// what makes SUNDIALS 6.4 recompute f(t_{n+1}, y_{n+1}) instead of reusing a wrong stage.
constexpr ErkTable kTables[] = {
    {"heun-euler", ARKODE_HEUN_EULER_2_1_2, 2},
    {"bogacki-shampine", ARKODE_BOGACKI_SHAMPINE_4_2_3, 3},
    {"dormand-prince", ARKODE_DORMAND_PRINCE_7_4_5, 5},
    {"verner", ARKODE_VERNER_8_5_6, 6},      // Verner 6(5), 8 stages
    {"fehlberg", ARKODE_FEHLBERG_13_7_8, 8}, // Fehlberg 8(7), 13 stages
};

constexpr bool same_names() {
  if (std::size(kTables) != kArkodeTableNames.size()) return false;
  for (std::size_t k = 0; k < kArkodeTableNames.size(); ++k)
    if (kArkodeTableNames[k] != kTables[k].name) return false;
  return true;
}
static_assert(same_names(), "kTables must list the names of kArkodeTableNames, in that order");
} // namespace

const ErkTable& erk_table(const std::string& name) {
  for (const ErkTable& t : kTables)
    if (name == t.name) return t;
  throw std::logic_error("ARKODE: no table \"" + name + "\" (the scene reader checks names)");
}

} // namespace granudiff::arkode

namespace granudiff {
int arkode_table_order(const std::string& table) {
  return arkode::erk_table(table).order;
}
} // namespace granudiff
