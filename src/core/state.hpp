#pragma once
// The live state of a run: plain data, advanced by a Stepper.
// Positions are unwrapped (never folded into the box), so displacements are differences of
// positions. Positions, velocities and spins refer to the same instant at every step boundary.
#include "src/core/pair_index.hpp"
#include "src/core/pair_list.hpp"

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace granudiff {

struct State {
  double time = 0;
  std::int64_t step = 0;
  Eigen::Array2Xd position; // unwrapped, one column per disk
  Eigen::Array2Xd velocity;
  Eigen::ArrayXd omega; // spin about +z, counter-clockwise positive
  PairList pairs;       // sorted by (i, j); rebuilt by the model's neighbour finder
  // Contact history of pairs[k] at history[k] (same index, one contiguous array, so that an
  // integrator can treat it as part of the state vector): the signed tangential displacement s
  // along t = z x n (n from j to i) accumulated since first contact; zero whenever the disks
  // do not touch. Empty in a frictionless scene, which keeps no history.
  std::vector<double> history;
  // Per-disk index and image shifts of `pairs` (src/core/pair_index.hpp), built with them by the
  // neighbour list; the pair loop checks that it was built for these pairs (their id) and builds
  // its own when not (pairs read from a file or copied alone): a cache, never a second truth.
  PairIndex pair_index;

  int size() const { return static_cast<int>(position.cols()); }
};

} // namespace granudiff
