#pragma once
// Exports of a run file's trajectory (/trajectory, with /final/radius and the /run box) for
// visualisation tools (`granudiff export`):
//  - extended XYZ, one frame per trajectory frame: N, then
//      Lattice="Lx 0 0 0 Ly 0 0 0 1" Properties=species:S:1:pos:R:2:radius:R:1:velo:R:2:omega:R:1
//      Time=t Step=s pbc="T T F"
//    and one line per disk: species ("small" for disks 0 .. N/2-1, "large" after), x y folded
//    into the box [0, Lx) x [0, Ly), radius, vx vy, omega (17 significant digits). Meant for OVITO.
//  - XDMF 3 (.xmf), a sidecar that holds no data: a temporal collection of one grid per frame,
//    Polyvertex topology, XY geometry from a hyperslab of /trajectory/position (unwrapped),
//    attributes radius (/final/radius), velocity (hyperslab of /trajectory/velocity, 2
//    components) and omega (of /trajectory/omega), on the nodes. The HDF5 file is named
//    relative to the .xmf's directory. Meant for ParaView (Xdmf3 reader).
// Both throw std::runtime_error when the file has no /trajectory (run.trajectory_every = 0).
#include <string>

namespace granudiff::io {

void export_xyz(const std::string& run_file, const std::string& out);
void export_xdmf(const std::string& run_file, const std::string& out);

} // namespace granudiff::io
