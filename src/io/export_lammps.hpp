#pragma once
// A packing (/packing) or a run file's final state (/final) as a LAMMPS data file
// (`granudiff export FILE.h5 --format lammps`), for the peer comparison (studies/peers/lammps):
//   atom_style sphere, 2D (zlo zhi = -0.5 0.5, z = 0), box [0, Lx) x [0, Ly);
//   Atoms: id type diameter density x y z, id = disk index + 1, type 1 = small (disks
//     0 .. N/2-1), 2 = large; positions folded into the box; density = 1 / (pi R^2), the area
//     density of a unit mass (LAMMPS 2022's read_data computes a sphere's mass as
//     (4/3) pi R^3 density even with dimension 2, so inputs must say `set group all mass 1.0`);
//   Velocities: id vx vy 0 0 0 omega (zeros for a packing at rest).
// 17 significant digits. Tangential histories cannot be given to LAMMPS: its contacts start with
// none, so a jammed packing relaxes its tangential springs in the first steps.
#include "src/io/packing_file.hpp"

#include <string>

namespace granudiff::io {

void export_lammps(const std::string& file, const std::string& out);
void write_lammps_data(const PackingRecord& packing, const std::string& title,
                       const std::string& out);

} // namespace granudiff::io
