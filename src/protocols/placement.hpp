#pragma once
// Random sequential placement of disks without overlap (the start of the seed's protocol).
// Deterministic for a seed: candidate k of disk i is drawn from the placement stream with
// counter (k, i). Large disks are placed first (they are the harder ones to fit).
#include "src/core/box.hpp"

#include <Eigen/Core>
#include <cstdint>

namespace granudiff {

// Throws InputError (key initial.placement) when a disk finds no free spot.
Eigen::Array2Xd place_randomly(const Eigen::ArrayXd& radius, const Box& box, std::uint64_t seed);

} // namespace granudiff
