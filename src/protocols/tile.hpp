#pragma once
// Large packings by tiling (`granudiff tile`): A x B copies of a prepared periodic packing side by
// side in a box A Lx x B Ly. Preparing 2e4 disks by compression takes minutes and the cost grows
// faster than N, so benchmarks at 2e5 - 1e6 disks tile a prepared packing instead.
//
// Copy c = a + A b (a = 0 .. A-1 along x, b = 0 .. B-1 along y) of disk i sits at
// x_i + (a Lx, b Ly) (x_i folded into the original box) with its velocity and spin. Numbering
// keeps the species convention (small disks first, src/core/particles.hpp): the h = N/2 small
// disks of every copy come first, copy by copy (c h + i), then the large ones
// (A B h + c h + (i - h)). A contact (i, j) of the original, j's image at minimum-image offset
// (kx, ky) boxes from i, joins copy c's i to copy ((a + kx) mod A, (b + ky) mod B)'s j: pairs that
// cross the original boundary connect neighbouring copies (and the tiled box's own boundary).
// Histories are carried as they are (s is symmetric in i, j: src/protocols/reorder.hpp).
// Every disk then has the same neighbours at the same separations, so phi, the virial per area
// (pressure), z, the elastic energy per disk and every force equal the original's; the measures
// are copied, not recomputed (tests/test_tile.cpp recomputes them). The result is curve ordered
// (src/protocols/reorder.hpp).
//
// Requires an even N (otherwise the small block of the tiled packing would not be its first half)
// and A, B >= 1; the caller checks that the packing is periodic.
#include "src/io/packing_file.hpp"

namespace granudiff {

PackingRecord tile_packing(const PackingRecord& packing, int copies_x, int copies_y);

// Parses "AxB" (A, B >= 1 integers); InputError naming --copies otherwise.
std::pair<int, int> parse_copies(const std::string& text);

} // namespace granudiff
