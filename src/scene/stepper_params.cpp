#include "src/scene/stepper_params.hpp"

#include "src/core/errors.hpp"
#include "src/scene/reader.hpp"

#include <algorithm>
#include <cmath>

namespace granudiff {

namespace {

// "a, b or c" (quoted: "\"a\", \"b\"" with `quote`).
template <class Names> std::string listed(const Names& names, const char* last, bool quote) {
  std::string out;
  const std::string q = quote ? "\"" : "";
  for (std::size_t k = 0; k < names.size(); ++k)
    out += (k == 0 ? "" : k + 1 == names.size() ? last : ", ") + q + std::string(names[k]) + q;
  return out;
}

const std::string kArkode = "integrator.stepper = \"arkode\"";

const Key kStepper{"integrator.stepper", "verlet",
                   listed(stepper_names(), " or ", false) + " (README \"Steppers\")"};
const Key kDt{"integrator.dt", 5e-4, "time step, > 0"};
const Key kSplitting{"integrator.splitting", "lie",
                     "how the kicks are split from the ERK steps: \"lie\" or \"strang\"", kArkode};
const Key kTable{"integrator.table", "dormand-prince",
                 "ERK table: " + listed(arkode_table_names(), ", ", false), kArkode};
const Key kAdaptive{"integrator.adaptive", false,
                    "rtol/atol error control with internal steps <= dt (false: one ERK step of dt)",
                    kArkode};
const Key kRtol{"integrator.rtol", 1e-8, "relative tolerance of adaptive steps, > 0", kArkode};
const Key kAtol{"integrator.atol", 1e-10, "absolute tolerance of adaptive steps, > 0", kArkode};

} // namespace

namespace {

template <class Kind, std::size_t N>
std::vector<std::string> names_of(const std::array<NamedKind<Kind>, N>& rows) {
  std::vector<std::string> out;
  for (const NamedKind<Kind>& row : rows)
    out.emplace_back(row.name);
  return out;
}

// The kind of `name` in `rows`; InputError naming `key` with the allowed names otherwise.
template <class Kind, std::size_t N>
Kind kind_of(const std::array<NamedKind<Kind>, N>& rows, std::string_view name, const char* key,
             bool quote) {
  for (const NamedKind<Kind>& row : rows)
    if (row.name == name) return row.kind;
  throw InputError(key, "\"" + std::string(name) + "\"",
                   "must be one of " + listed(names_of(rows), ", ", quote));
}

} // namespace

std::string stepper_name(StepperKind kind) {
  for (const NamedKind<StepperKind>& row : kStepperNames)
    if (row.kind == kind) return std::string(row.name);
  return "?"; // not reached: every kind has a row
}

const std::vector<std::string>& stepper_names() {
  static const std::vector<std::string> names = names_of(kStepperNames);
  return names;
}

const std::vector<std::string>& arkode_table_names() {
  static const std::vector<std::string> names = names_of(kErkTableNames);
  return names;
}

ErkTableKind erk_table_kind(std::string_view name) {
  return kind_of(kErkTableNames, name, "integrator.table", true);
}

StepperKind stepper_kind(std::string_view name) {
  return kind_of(kStepperNames, name, "integrator.stepper", false);
}

StepperOptions read_stepper_options(Reader& in) {
  // The ARKODE options given explicitly (before reading records their defaults).
  std::vector<const Key*> arkode_given;
  for (const Key* key : {&kSplitting, &kTable, &kAdaptive, &kRtol, &kAtol})
    if (in.has(*key)) arkode_given.push_back(key);
  StepperOptions o;
  const std::string name = in.string(kStepper);
  o.dt = in.number(kDt);
  in.require(o.dt > 0 && std::isfinite(o.dt), kDt, o.dt, "must be > 0");
  const std::string splitting = in.string(kSplitting), table = in.string(kTable);
  o.adaptive = in.boolean(kAdaptive);
  o.rtol = in.number(kRtol);
  in.require(o.rtol > 0 && std::isfinite(o.rtol), kRtol, o.rtol, "must be > 0");
  o.atol = in.number(kAtol);
  in.require(o.atol > 0 && std::isfinite(o.atol), kAtol, o.atol, "must be > 0");
  o.stepper = stepper_kind(name);
  // integrator.splitting and integrator.table are checked for every stepper: a typo is an error.
  if (splitting != "lie" && splitting != "strang")
    throw InputError("integrator.splitting", "\"" + splitting + "\"",
                     "must be \"lie\" or \"strang\"");
  o.splitting = splitting == "strang" ? Splitting::strang : Splitting::lie;
  o.table = erk_table_kind(table);
  // The ARKODE options mean nothing to another stepper: given explicitly, they are a mistake
  // (their defaults are recorded for every stepper all the same).
  if (o.stepper != StepperKind::arkode && !arkode_given.empty()) {
    const Key& key = *arkode_given.front();
    throw InputError(key.name(), in.shown(key),
                     "applies to " + kArkode + " only (the stepper is \"" +
                         stepper_name(o.stepper) + "\")");
  }
  return o;
}

} // namespace granudiff
