#pragma once
// Cell list plus Verlet list with a skin. A pair (i < j) is listed when its centre distance is
// below R_i + R_j + skin; the list is rebuilt when some disk has moved more than skin / 2 since
// the last build, so no contact can be missed in between. Histories survive every rebuild
// (sorted merge on (i, j)) and every crossing of the periodic boundary (positions are unwrapped
// and separations use the minimum image). Cost O(N) per build, no O(N^2) path.
#include "src/core/archive.hpp"
#include "src/core/box.hpp"
#include "src/core/pair_index.hpp"
#include "src/core/state.hpp"

#include <Eigen/Core>
#include <vector>

namespace granudiff {

class NeighbourList {
public:
  // `radius`: the radii the list will be built with (only their largest is kept: the radii
  // themselves are the model's, passed to every refresh, so that the list holds no copy of them).
  NeighbourList(const Box& box, const Eigen::ArrayXd& radius, double skin);

  // Rebuilds state.pairs if needed; returns true when it did. With keep_history, state.history
  // is rebuilt alongside, each pair keeping its value. `radius`: the disks' radii, the same on
  // every call (those given to the constructor). `owners`: the pair loop's disk segments per
  // thread (src/core/pair_index.hpp), over which the displacement check runs, so that each
  // thread reads the positions its own core wrote (empty: a static split).
  bool refresh(State& state, const Eigen::ArrayXd& radius, bool keep_history,
               const OwnedRanges& owners = {});
  // The check of refresh, counted by the caller: the reference positions of the last build
  // (nullptr when it was not for n disks: refresh rebuilds) and the squared displacement beyond
  // which a disk makes refresh rebuild; refresh_counted then decides on the count of such disks.
  const double* reference(int n) const {
    return reference_.cols() == n ? reference_.data() : nullptr;
  }
  double limit2() const { return 0.25 * skin_ * skin_; }
  bool refresh_counted(State& state, const Eigen::ArrayXd& radius, bool keep_history, long beyond);
  void rebuild(State& state, const Eigen::ArrayXd& radius, bool keep_history);
  long builds() const { return builds_; }
  // True when the box is periodic and large enough that a listed pair's minimum image cannot
  // change before the next build: its separation stays below 2 R_max + 2 skin (no disk moves
  // more than skin / 2), which must be under half of each box length (src/core/pair_index.hpp).
  bool images_hold() const {
    const double reach = 2 * max_radius_ + 2 * skin_;
    return box_.periodic && 2 * reach < box_.lx && 2 * reach < box_.ly;
  }
  // A new box (compression): the next refresh rebuilds the list.
  void set_box(const Box& box) {
    box_ = box;
    reference_.resize(2, 0);
  }
  // The reference positions and the build count, for a checkpoint.
  void save(Archive& out) const {
    out.put_array("list_reference", reference_);
    out.put_int("list_builds", builds_);
  }
  void load(const Archive& in) {
    in.get_array("list_reference", reference_, 2);
    builds_ = in.get_int("list_builds");
  }

private:
  std::vector<Pair> find_pairs(const Eigen::Array2Xd& position, const Eigen::ArrayXd& radius) const;

  Box box_;
  double skin_;
  double max_radius_;
  Eigen::Array2Xd reference_; // positions at the last build
  long builds_ = 0;
};

} // namespace granudiff
