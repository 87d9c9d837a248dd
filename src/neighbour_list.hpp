#pragma once
// Cell list plus Verlet list with a skin. A pair (i < j) is listed when its centre distance is
// below R_i + R_j + skin; the list is rebuilt when some disk has moved more than skin / 2 since
// the last build, so no contact can be missed in between. Histories survive every rebuild
// (sorted merge on (i, j)) and every crossing of the periodic boundary (positions are unwrapped
// and separations use the minimum image). Cost O(N) per build, no O(N^2) path.
#include "src/box.hpp"
#include "src/state.hpp"

#include <Eigen/Core>
#include <vector>

namespace granudiff {

class NeighbourList {
public:
  NeighbourList(const Box& box, Eigen::ArrayXd radius, double skin);

  // Rebuilds state.pairs if needed; returns true when it did. With keep_history, state.history
  // is rebuilt alongside, each pair keeping its value.
  bool refresh(State& state, bool keep_history);
  void rebuild(State& state, bool keep_history);
  long builds() const { return builds_; }

private:
  std::vector<Pair> find_pairs(const Eigen::Array2Xd& position) const;

  Box box_;
  Eigen::ArrayXd radius_;
  double skin_;
  double max_radius_;
  Eigen::Array2Xd reference_; // positions at the last build
  long builds_ = 0;
};

} // namespace granudiff
