#pragma once
// The model's parameters (models/make_model.hpp): the disks of [system], the contact law of
// [contact], the agitation of [agitation], the Verlet skin of [neighbours] and run.seed (the
// kicks' stream). Read by src/scene/scene.cpp.
#include "src/scene/calibration_params.hpp"

#include <cstdint>
#include <optional>
#include <string>

namespace granudiff {

struct AgitationParams {
  double gamma;                  // background damping rate: force -m gamma v
  double Gamma;                  // kick strength: impulse sqrt(Gamma dt) R per step, <R . R> = 1
                                 // (with a calibration: the free-disk guess 4 m gamma T; with
                                 // Gamma_from: NaN until the run layer reads the file)
  std::string noise = "uniform"; // distribution of R: "uniform" or "gaussian"
  std::optional<CalibrationParams> calibration; // set by agitation.temperature
  std::string Gamma_from; // agitation.Gamma_from: a run file whose calibrated Gamma to use; ""
};

struct ModelParams {
  int n = 0;                                       // disks: N/2 small, N - N/2 large
  double r_small = 0.5, r_large = 0.7, mass = 1.0; // radii, and the mass of every disk
  double kn = 2e5, kt = 2e5, mu = 0.1, gamma_n = 5.0;
  std::optional<AgitationParams> agitation; // absent: no damping and no kicks
  double skin = 0.3;
  std::uint64_t seed = 0;
  bool frictional() const { return mu > 0 && kt > 0; }
};

} // namespace granudiff
