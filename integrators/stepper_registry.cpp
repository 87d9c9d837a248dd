#include "integrators/arkode/arkode_erk.hpp"
#include "integrators/baoab.hpp"
#include "integrators/euler_maruyama.hpp"
#include "integrators/gjf.hpp"
#include "integrators/stepper.hpp"
#include "integrators/stochastic_heun.hpp"
#include "integrators/verlet_kick.hpp"
#include "src/core/errors.hpp"

#include <algorithm>
#include <functional>
#include <utility>

namespace granudiff {

namespace {
using Factory = std::function<std::unique_ptr<Stepper>(const StepperOptions&)>;

// One row per stepper.
const std::vector<std::pair<std::string, Factory>>& registry() {
  static const std::vector<std::pair<std::string, Factory>> rows = {
      {"verlet", [](const StepperOptions& o) { return std::make_unique<VerletKick>(o.dt); }},
      {"heun", [](const StepperOptions& o) { return std::make_unique<StochasticHeun>(o.dt); }},
      {"euler", [](const StepperOptions& o) { return std::make_unique<EulerMaruyama>(o.dt); }},
      {"baoab", [](const StepperOptions& o) { return std::make_unique<Baoab>(o.dt); }},
      {"gjf", [](const StepperOptions& o) { return std::make_unique<GronbechJensenFarago>(o.dt); }},
      {"arkode", [](const StepperOptions& o) { return std::make_unique<ArkodeErk>(o); }},
  };
  return rows;
}

std::string join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& k : names)
    out += (out.empty() ? "" : ", ") + k;
  return out;
}
} // namespace

const std::vector<std::string>& stepper_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const auto& row : registry())
      out.push_back(row.first);
    return out;
  }();
  return names;
}

void validate_stepper_options(const StepperOptions& o) {
  const auto& names = stepper_names();
  if (std::find(names.begin(), names.end(), o.name) == names.end())
    throw InputError("integrator.stepper", "\"" + o.name + "\"", "must be one of " + join(names));
  if (o.splitting != "lie" && o.splitting != "strang")
    throw InputError("integrator.splitting", "\"" + o.splitting + "\"",
                     "must be \"lie\" or \"strang\"");
  validate_arkode_options(o); // integrator.table (checked for every stepper: a typo is an error)
}

std::unique_ptr<Stepper> make_stepper(const StepperOptions& o) {
  validate_stepper_options(o);
  for (const auto& [key, factory] : registry())
    if (key == o.name) return factory(o);
  throw InputError("integrator.stepper", "\"" + o.name + "\"",
                   "must be one of " + join(stepper_names()));
}

} // namespace granudiff
