#pragma once
// What a stepper is built from (the [integrator] section of a scene), its reader, and the names
// a scene may give: the stepper kinds and the ARKODE tables, as plain data (the steppers
// themselves live in integrators/, which includes this file; README "Steppers").
#include <array>
#include <string>
#include <string_view>
#include <vector>

namespace granudiff {

class Reader;

// A name of a scene key's value and the kind it stands for: one row of a name table.
template <class Kind> struct NamedKind {
  Kind kind;
  std::string_view name;
};

// Every stepper, in the order of the name table: the registry's rows (each stepper's own .cpp
// registers its row, integrators/stepper.hpp: StepperRow). A new value makes the compiler list
// each `switch` on the kind.
enum class StepperKind { verlet, heun, euler, baoab, gjf, arkode };

// integrator.stepper
inline constexpr std::array<NamedKind<StepperKind>, 6> kStepperNames{{
    {StepperKind::verlet, "verlet"},
    {StepperKind::heun, "heun"},
    {StepperKind::euler, "euler"},
    {StepperKind::baoab, "baoab"},
    {StepperKind::gjf, "gjf"},
    {StepperKind::arkode, "arkode"},
}};

// The ERK tables of integrator.table, in the order of their name table (the SUNDIALS tables
// behind them: integrators/arkode/erk_tables.cpp, a `switch`).
enum class ErkTableKind { heun_euler, bogacki_shampine, dormand_prince, verner, fehlberg };
// integrator.table
inline constexpr std::array<NamedKind<ErkTableKind>, 5> kErkTableNames{{
    {ErkTableKind::heun_euler, "heun-euler"},
    {ErkTableKind::bogacki_shampine, "bogacki-shampine"},
    {ErkTableKind::dormand_prince, "dormand-prince"},
    {ErkTableKind::verner, "verner"},
    {ErkTableKind::fehlberg, "fehlberg"},
}};

// integrator.splitting: how ARKODE's ERK steps and the kicks are split (README "Steppers").
enum class Splitting { lie, strang };

std::string stepper_name(StepperKind kind);
// Names accepted by integrator.stepper, in table order.
const std::vector<std::string>& stepper_names();
// Names accepted by integrator.table, in table order.
const std::vector<std::string>& arkode_table_names();
// The table of a name (case-sensitive); InputError naming integrator.table, the value and the
// valid names otherwise.
ErkTableKind erk_table_kind(std::string_view name);
// The kind of a stepper name (case-sensitive); InputError naming integrator.stepper, the value
// and the valid names otherwise.
StepperKind stepper_kind(std::string_view name);

struct StepperOptions {
  StepperKind stepper = StepperKind::verlet;
  double dt = 5e-4;
  // arkode only
  // lie (the default: reproduces the defining free-disk AR(1), README "Steppers") or strang:
  // how the kicks are split from the ERK steps
  Splitting splitting = Splitting::lie;
  ErkTableKind table = ErkTableKind::dormand_prince;
  bool adaptive = false; // false: one fixed ERK step of dt per macro step
  double rtol = 1e-8, atol = 1e-10;
};

// Reads [integrator] (defaults recorded for every stepper) and validates it: stepper, table and
// splitting names; dt, rtol, atol > 0; and the ARKODE options (splitting, table, adaptive, rtol,
// atol), when given explicitly, only with stepper "arkode". InputError naming the key otherwise.
StepperOptions read_stepper_options(Reader& in);

} // namespace granudiff
