#include "integrators/stepper_options.hpp"

#include "integrators/stepper.hpp"
#include "src/core/errors.hpp"
#include "src/scene/reader.hpp"

#include <cmath>
#include <vector>

namespace granudiff {

namespace {

const std::string kArkode = "integrator.stepper = \"arkode\"";

const Key kStepper{"integrator.stepper", "verlet",
                   "verlet, heun, euler, baoab, gjf or arkode (README \"Steppers\")"};
const Key kDt{"integrator.dt", 5e-4, "time step, > 0"};
const Key kSplitting{"integrator.splitting", "lie",
                     "how the kicks are split from the ERK steps: \"lie\" or \"strang\"", kArkode};
const Key kTable{"integrator.table", "dormand-prince",
                 "ERK table: heun-euler, bogacki-shampine, dormand-prince, verner, fehlberg",
                 kArkode};
const Key kAdaptive{"integrator.adaptive", false,
                    "rtol/atol error control with internal steps <= dt (false: one ERK step of dt)",
                    kArkode};
const Key kRtol{"integrator.rtol", 1e-8, "relative tolerance of adaptive steps, > 0", kArkode};
const Key kAtol{"integrator.atol", 1e-10, "absolute tolerance of adaptive steps, > 0", kArkode};

} // namespace

StepperOptions read_stepper_options(Reader& in) {
  // The ARKODE options given explicitly (before reading records their defaults).
  std::vector<const Key*> arkode_given;
  for (const Key* key : {&kSplitting, &kTable, &kAdaptive, &kRtol, &kAtol})
    if (in.has(*key)) arkode_given.push_back(key);
  StepperOptions o;
  o.name = in.string(kStepper);
  o.dt = in.number(kDt);
  in.require(o.dt > 0 && std::isfinite(o.dt), kDt, o.dt, "must be > 0");
  o.splitting = in.string(kSplitting);
  o.table = in.string(kTable);
  o.adaptive = in.boolean(kAdaptive);
  o.rtol = in.number(kRtol);
  in.require(o.rtol > 0 && std::isfinite(o.rtol), kRtol, o.rtol, "must be > 0");
  o.atol = in.number(kAtol);
  in.require(o.atol > 0 && std::isfinite(o.atol), kAtol, o.atol, "must be > 0");
  validate_stepper_options(o); // names of steppers, tables and splittings
  // The ARKODE options mean nothing to another stepper: given explicitly, they are a mistake
  // (their defaults are recorded for every stepper all the same).
  if (o.name != "arkode" && !arkode_given.empty()) {
    const Key& key = *arkode_given.front();
    throw InputError(key.name(), in.shown(key),
                     "applies to " + kArkode + " only (the stepper is \"" + o.name + "\")");
  }
  return o;
}

} // namespace granudiff
