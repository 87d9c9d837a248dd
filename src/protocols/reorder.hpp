#pragma once
// Curve-ordered packings: disks renumbered so that neighbours in space are neighbours in memory
// (cache locality of the pair loop at N = 2e5 - 1e6). Applied at the end of `prepare` and of
// `tile`; a run never permutes disks, so observers keep the identity of each disk.
//
// Order: within each species block (small disks 0 .. N/2-1, large N/2 .. N-1, the scene's
// convention, src/core/particles.hpp) the disks of the box's first half across its longer side
// (coordinate u < L / 2 along that side) come first, then those of the second half; each half's
// disks are sorted by the Hilbert index of their cell, cells of side `cell` (one small diameter
// by default) over the box, ties kept in the old order (stable), except the disks within
// seam_layer_width of the two seams where the halves meet (u = L / 2, and u = 0 = L across the
// periodic boundary): those come at the end of the first half and at the start of the second,
// sorted by their distance to the seam in steps of half a cell, nearest the block's middle
// (then along the curve).
// So two threads, which own the two halves of each block's index range (src/core/pair_index.hpp,
// owned_ranges: each block's pair entries split in two), meet along two straight cuts across the
// shorter side, and the disks one thread reads of the other's are a contiguous run of indices
// beside the split: fewer cache lines cross between the cores (studies/bench/PROFILE.md, round
// eighteen). The permutation never mixes the species.
//
// Permuting carries the contact pairs and their histories: a pair (i, j) becomes (p(i), p(j)),
// swapped when p(i) > p(j) so that i < j holds again, and the list is re-sorted. The history s
// is NOT negated by such a swap: n and t = z x n flip, but the slip velocity
// v_t = (v_i - v_j) . t - (l_i w_i + l_j w_j) does not ((v_i - v_j) and t both flip, the spin
// term is symmetric), so s = integral of v_t is symmetric in i, j; with it F_t = -Kt delta^{1/2} s
// is symmetric, the force F_t t on the new i (the old j) is the old -F_t t, and both torques
// -l F_t are unchanged (models/contact_geometry.hpp, models/tangential_mindlin.hpp,
// models/disk_model.hpp). The physical tangential displacement s t does flip, as it must.
// tests/test_reorder.cpp checks the forces exactly and that a negated history would differ.
#include "src/io/packing_file.hpp"

#include <vector>

namespace granudiff {

// The width of the seams' layers: three largest radii, the pair list's reach 2 R_max + skin for a
// skin up to R_max (the default skin is 0.3, the largest radius 0.7).
inline double seam_layer_width(const Eigen::ArrayXd& radius) {
  return 3 * radius.maxCoeff();
}

// new_index[i] = p(i), the position of old disk i in the curve order of `packing`
// (positions folded into the box or not: they are folded here).
std::vector<int> curve_order(const PackingRecord& packing, double cell = 1.0);

// Applies new_index (a permutation that keeps each species block in place) to positions,
// velocities, spins, radii, pairs and histories.
void permute(PackingRecord& packing, const std::vector<int>& new_index);

// curve_order then permute.
void order_along_curve(PackingRecord& packing, double cell = 1.0);

} // namespace granudiff
