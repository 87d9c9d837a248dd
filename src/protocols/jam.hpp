#pragma once
// The jamming point of a scene's packings (`granudiff jam`).
//
// For each of jam.seeds seeds (run.seed, run.seed + 1, ...): the preparation protocol of
// src/protocols/compress.hpp (random placement in the initial box, affine steps of prepare.dphi,
// FIRE to prepare.force_tolerance, no agitation) from the initial box upwards, recording after
// every relaxation phi, the pressure P, the contact number z and the elastic energy per disk, until
// P / Kn exceeds jam.pressure_stop or phi reaches jam.phi_max. phi_J of a seed is the first
// phi of the final jammed branch: the first phi with P / Kn > jam.pressure_threshold after which
// the pressure stays above it up to the stop (small packings jam, then unjam in a
// rearrangement, near the onset). Its resolution is prepare.dphi. The report is the mean over
// seeds, their standard deviation and the standard error of the mean.
//
// Why a threshold of 1e-6 Kn: below jamming a relaxed packing keeps contact forces of the order
// of the force tolerance (1e-4 = 5e-10 Kn in force units, lengths in small diameters), so P / Kn
// stays below about 1e-8 (measured: 1e-11 to 5e-9); one dphi = 1e-3 step past jamming gives
// P / Kn ~ (dphi)^{3/2} ~ 3e-5 (Hertz: P ~ Kn (phi - phi_J)^{3/2}; measured 3e-6 to 2e-5 on the
// first jammed step). 1e-6 sits two decades above the floor and below the first step's rise.
// Measured (N = 256, 5 seeds): thresholds 1e-8, 1e-7, 1e-6 give phi_J = 0.8190, 0.8192, 0.8194;
// 1e-5 gives 0.8202 (some first jammed steps stay below it).
#include "src/io/jam_file.hpp"
#include "src/protocols/compress.hpp"
#include "src/scene/packing_params.hpp"
#include "src/scene/prepare_params.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace granudiff {

// The packings start from `params`, seed k from model.seed + k; the pressure is in units of
// the model's normal stiffness (Model::normal_stiffness). Throws InputError (jam.phi_max) when a
// packing does not jam below jam.phi_max.
JamResult
measure_jamming(const PackingParams& params, const JamParams& jam,
                const std::function<void(std::uint64_t seed, const CompressionStep&)>& progress);

} // namespace granudiff
