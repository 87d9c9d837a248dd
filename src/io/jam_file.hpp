#pragma once
// The jam file (granudiff jam --out), README "Jam file": /jam attributes phi_J (mean), phi_J_std,
// phi_J_error, seeds, pressure_threshold, pressure_stop, dphi, wall_seconds; datasets phi_J,
// z_J, seed [k]; per seed /jam/seed_<s>/ phi, pressure (P / Kn), contact_number, energy,
// residual, relaxation_steps.
#include "src/io/packing_file.hpp"
#include "src/scene/prepare_params.hpp"

#include <cstdint>
#include <string>
#include <toml++/toml.h>
#include <vector>

namespace granudiff {

// The result of src/protocols/jam.hpp (measure_jamming), per seed and over seeds.
struct JamCurve {
  std::uint64_t seed = 0;
  CompressionLog log;
  double phi_J = 0; // start of the final branch with P / Kn above the threshold
  double z_J = 0;   // contact number there
};

struct JamResult {
  std::vector<JamCurve> curves;
  double phi_J_mean = 0, phi_J_std = 0, phi_J_error = 0; // std: over seeds (0 for one seed)
  double seconds = 0;
};

// `jam` and `dphi` (prepare.dphi) are the measurement's parameters; `resolved` the scene's keys
// for /parameters.
void write_jam(const std::string& path, const JamResult& result, const JamParams& jam, double dphi,
               const toml::table& resolved);

} // namespace granudiff
