#pragma once
// The calibration keys of [agitation] (agitation.temperature and agitation.calibration_*,
// agitation.Gamma_max): parameters of src/protocols/calibrate.hpp, with their reader. The keys
// are declared in calibration_params.cpp.
#include <cstdint>

namespace granudiff {

class Reader;

// Calibration of Gamma to a target temperature (agitation.temperature).
struct CalibrationParams {
  double temperature = 0;             // target T = m<v^2>/2, > 0
  double tolerance = 0.01;            // relative: |T - target| and 3 standard errors below this
  std::int64_t block = 2000;          // steps per measuring block
  std::int64_t warmup = 200'000;      // steps run (unmeasured) once T is within 3 tol of target
  std::int64_t max_steps = 2'000'000; // equilibration longer than this is an error
  double Gamma_max = 0; // a calibration needing more is an error (default 100 x guess)
};

// The free-disk kick strength of temperature T, Gamma = 4 m gamma T (models/agitation.hpp):
// the calibration's first guess.
inline double free_disk_Gamma(double mass, double gamma, double temperature) {
  return 4 * mass * gamma * temperature;
}

// Reads agitation.temperature (required) and the calibration keys of a calibrated scene with
// disks of mass `mass` and damping `gamma`; InputError naming the key otherwise.
CalibrationParams read_calibration(Reader& in, double mass, double gamma);

// For a scene that does not calibrate (no agitation.temperature): InputError naming the first
// calibration key given (agitation.temperature itself is not checked).
void refuse_calibration_keys(const Reader& in);

} // namespace granudiff
