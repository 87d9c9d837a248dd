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

// Every stepper, in the order the name table and the registry (integrators/stepper_registry.cpp)
// list them. A new value makes the compiler list each `switch` that chooses a stepper.
enum class StepperKind { verlet, heun, euler, baoab, gjf, arkode };

struct StepperName {
  StepperKind kind;
  std::string_view name; // integrator.stepper
};
inline constexpr std::array<StepperName, 6> kStepperNames{{
    {StepperKind::verlet, "verlet"},
    {StepperKind::heun, "heun"},
    {StepperKind::euler, "euler"},
    {StepperKind::baoab, "baoab"},
    {StepperKind::gjf, "gjf"},
    {StepperKind::arkode, "arkode"},
}};

// Names accepted by integrator.table (the SUNDIALS tables behind them:
// integrators/arkode/erk_tables.cpp).
inline constexpr std::array<std::string_view, 5> kArkodeTableNames{
    "heun-euler", "bogacki-shampine", "dormand-prince", "verner", "fehlberg"};

std::string stepper_name(StepperKind kind);
// Names accepted by integrator.stepper, in table order.
const std::vector<std::string>& stepper_names();
// Names accepted by integrator.table, in table order.
const std::vector<std::string>& arkode_table_names();
// The kind of a stepper name (case-sensitive); InputError naming integrator.stepper, the value
// and the valid names otherwise.
StepperKind stepper_kind(std::string_view name);

struct StepperOptions {
  StepperKind stepper = StepperKind::verlet;
  double dt = 5e-4;
  // arkode only
  // "lie" (the default: reproduces the defining free-disk AR(1), README "Steppers") or
  // "strang": how the kicks are split from the ERK steps
  std::string splitting = "lie";
  std::string table = "dormand-prince";
  bool adaptive = false; // false: one fixed ERK step of dt per macro step
  double rtol = 1e-8, atol = 1e-10;
};

// Throws InputError for an option value no stepper accepts (stepper, splitting or table name),
// listing the valid ones.
void validate_stepper_options(const StepperOptions& options);

// Reads [integrator] (defaults recorded for every stepper) and validates it: stepper, table and
// splitting names; dt, rtol, atol > 0; and the ARKODE options (splitting, table, adaptive, rtol,
// atol), when given explicitly, only with stepper "arkode". InputError naming the key otherwise.
StepperOptions read_stepper_options(Reader& in);

} // namespace granudiff
