#pragma once
// The jam file (granudiff jam --out), README "Jam file": /jam attributes phi_J (mean), phi_J_std,
// phi_J_error, seeds, pressure_threshold, pressure_stop, dphi, wall_seconds; datasets phi_J,
// z_J, seed [k]; per seed /jam/seed_<s>/ phi, pressure (P / Kn), contact_number, energy,
// residual, relaxation_steps.
#include "src/protocols/jam.hpp"
#include "src/scene/scene.hpp"

#include <string>

namespace granudiff {

void write_jam(const std::string& path, const JamResult& result, const Scene& scene);

} // namespace granudiff
