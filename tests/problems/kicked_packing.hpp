#pragma once
// A strongly agitated frictional packing for tests that need contacts, list rebuilds and
// histories within a few hundred steps: 160 disks (80 of R = 0.5, 80 of R = 0.7, area 186.0) in
// a 17.61 x 17.61 periodic box, phi = 0.60, kicked hard (free-disk T = Gamma / 4 = 10) so that
// disks collide all the time and the list is rebuilt every few tens of steps.
namespace granudiff::test {

inline constexpr const char* kKickedPacking = R"(
[system]
n = 160
box = [17.61, 17.61]
[contact]
kn = 2e5
kt = 2e5
mu = 0.1
gamma_n = 5.0
[agitation]
gamma = 1.0
Gamma = 40.0
[initial]
placement = "random"
[integrator]
dt = 5e-4
[run]
steps = 0
seed = 20261213
)";

} // namespace granudiff::test
