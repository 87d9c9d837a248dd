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

// The list's check, as refresh makes it and as a stepper may count it in its own pass over the
// disks: disk d is beyond when its squared displacement from the last build's position exceeds
// limit2 = (skin / 2)^2. reference == nullptr: no build for these disks yet (the next refresh
// builds the list).
struct SkinCheck {
  const double* reference = nullptr; // (x, y) of disk d at 2 d, 2 d + 1
  double limit2 = 0;
  // Whether disk d at x (the same layout) is beyond; reference must not be null.
  bool beyond(const double* __restrict x, int d) const {
    const double dx = x[2 * d] - reference[2 * d], dy = x[2 * d + 1] - reference[2 * d + 1];
    return dx * dx + dy * dy > limit2;
  }
  // The disks in [first, last) beyond: an integer sum, which the compiler vectorises (a maximum
  // of doubles it does not), the same on any split.
  long count_beyond(const double* __restrict x, int first, int last) const {
    long count = 0;
    for (int d = first; d < last; ++d)
      count += beyond(x, d);
    return count;
  }
};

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
  // The check of refresh for n disks, for a caller that counts it; refresh_counted then decides
  // on the count of disks beyond it (a null reference: it builds the list).
  SkinCheck check(int n) const {
    return {reference_.cols() == n ? reference_.data() : nullptr, 0.25 * skin_ * skin_};
  }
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

  // Frees the buffers kept from build to build (Model::release_buffers).
  void release_buffers() {
    std::vector<int>().swap(cell_), std::vector<int>().swap(cell_start_);
    std::vector<int>().swap(members_);
    std::vector<Pair>().swap(spare_pairs_), std::vector<double>().swap(spare_history_);
  }

private:
  // The list for these positions into `out` (its buffer reused); `previous_rows`: the n + 1 row
  // starts of the list it replaces (null: none), which size its parts.
  void find_pairs(const Eigen::Array2Xd& position, const Eigen::ArrayXd& radius,
                  const std::int32_t* previous_rows, std::vector<Pair>& out);

  Box box_;
  double skin_;
  double max_radius_;
  Eigen::Array2Xd reference_; // positions at the last build
  long builds_ = 0;
  // Buffers kept from one build to the next, so that a build maps no new memory (a fresh
  // buffer costs a page fault or a mapping call per page and an unmapping, serial): the cell
  // sort's, and the list and history the last build replaced (the next build's output).
  // README "Memory".
  std::vector<int> cell_, cell_start_, members_;
  std::vector<Pair> spare_pairs_;
  std::vector<double> spare_history_;
};

} // namespace granudiff
