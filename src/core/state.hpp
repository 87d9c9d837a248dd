#pragma once
// The live state of a run: plain data, advanced by a Stepper.
// Positions are unwrapped (never folded into the box), so displacements are differences of
// positions. Positions, velocities and spins refer to the same instant at every step boundary.
#include "src/core/pair_index.hpp"

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace granudiff {

// One listed pair, i < j.
struct Pair {
  std::int32_t i, j;
};

struct State {
  double time = 0;
  std::int64_t step = 0;
  Eigen::Array2Xd position; // unwrapped, one column per disk
  Eigen::Array2Xd velocity;
  Eigen::ArrayXd omega;    // spin about +z, counter-clockwise positive
  std::vector<Pair> pairs; // sorted by (i, j); rebuilt by the model's neighbour finder
  // Contact history of pairs[k] at history[k] (same index, one contiguous array, so that an
  // integrator can treat it as part of the state vector): the signed tangential displacement s
  // along t = z x n (n from j to i) accumulated since first contact; zero whenever the disks
  // do not touch. Empty in a frictionless scene, which keeps no history.
  std::vector<double> history;
  // Per-disk index of `pairs` (src/core/pair_index.hpp), built with them by the neighbour list;
  // the pair loop checks its fingerprint and builds its own when it does not match the pairs
  // (pairs read from a file or copied alone), so it is a cache, never a second truth.
  PairIndex pair_index;

  int size() const { return static_cast<int>(position.cols()); }
};

} // namespace granudiff
