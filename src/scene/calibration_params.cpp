#include "src/scene/calibration_params.hpp"

#include "src/scene/reader.hpp"

#include <cmath>

namespace granudiff {

namespace {

const KeyCondition kWhen = only_with("agitation.temperature", "a calibrated Gamma");

const Key kTemperature{"agitation.temperature", derived("-"),
                       "instead of Gamma: target T = m<v^2>/2, > 0; Gamma is calibrated, then "
                       "frozen"};
const Key kTolerance{"agitation.calibration_tolerance", 0.01,
                     "relative tolerance on T (and 3 standard errors below it), in (0, 0.5)",
                     kWhen};
const Key kBlock{"agitation.calibration_block", 2000,
                 "steps per measuring block, >= run.check_every", kWhen};
const Key kWarmup{"agitation.calibration_warmup", 200'000,
                  "unmeasured steps once T is within 3 tolerances (ageing), >= 0", kWhen};
const Key kMaxSteps{"agitation.calibration_max_steps", 2'000'000,
                    "longer equilibration is an error (exit 2), >= calibration_block", kWhen};
const Key kGammaMax{"agitation.Gamma_max", derived("100 x 4 m gamma T"),
                    "a calibration needing more is an error (exit 2), > 0", kWhen};

} // namespace

CalibrationParams read_calibration(Reader& in, double mass, double gamma) {
  CalibrationParams c;
  c.temperature = in.number(kTemperature, std::nullopt);
  in.require(c.temperature > 0 && std::isfinite(c.temperature), kTemperature, c.temperature,
             "must be > 0");
  c.tolerance = in.number(kTolerance);
  in.require(c.tolerance > 0 && c.tolerance < 0.5, kTolerance, c.tolerance,
             "must be > 0 and below 0.5 (relative)");
  c.block = in.integer(kBlock);
  in.require(c.block >= 1, kBlock, double(c.block), "must be >= 1 steps");
  c.warmup = in.integer(kWarmup);
  in.require(c.warmup >= 0, kWarmup, double(c.warmup), "must be >= 0 steps");
  c.max_steps = in.integer(kMaxSteps);
  in.require(c.max_steps >= c.block, kMaxSteps, double(c.max_steps),
             "must be at least agitation.calibration_block = " + std::to_string(c.block));
  c.Gamma_max = in.number(kGammaMax, 100 * free_disk_Gamma(mass, gamma, c.temperature));
  in.require(c.Gamma_max > 0 && std::isfinite(c.Gamma_max), kGammaMax, c.Gamma_max, "must be > 0");
  return c;
}

void refuse_calibration_keys(const Reader& in) {
  for (const Key* key : {&kTolerance, &kBlock, &kWarmup, &kMaxSteps, &kGammaMax})
    in.refuse_given(*key);
}

} // namespace granudiff
