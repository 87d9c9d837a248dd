// The Verlet family's fused per-disk passes (integrators/half_kick.hpp) against references.
// half_kick_and_agitation, verlet's second half kick fused into the agitation's pass, against:
// half_kick then apply_agitation, the two passes it replaces (each checked on its own: the
// free-disk and stepper tests). Tolerance: none, the same bits for every velocity and spin, on 1, 2
// and 3 threads, with the pair loop's owned ranges and without, for uniform and Gaussian noise.
#include "integrators/half_kick.hpp"
#include "models/agitation.hpp"
#include "src/core/threads.hpp"

#include <catch2/catch.hpp>

#include <random>

using namespace granudiff;

namespace {

// 1001 disks (odd: the last Philox pair has one disk) with random velocities, spins, forces,
// torques and two masses.
struct Disks {
  Particles particles = Particles::binary(1001, 0.5, 0.7, 1.0);
  State state;
  Forces forces;
  Disks() {
    const int n = particles.size();
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    particles.mass = 1 + 0.96 * (particles.radius > 0.6).cast<double>();
    particles.inv_mass = 1 / particles.mass;
    particles.inv_inertia = 2 / (particles.mass * particles.radius.square());
    state.position = Eigen::Array2Xd::Zero(2, n);
    state.velocity = Eigen::Array2Xd::NullaryExpr(2, n, [&] { return u(rng); });
    state.omega = Eigen::ArrayXd::NullaryExpr(n, [&] { return u(rng); });
    state.step = 12345;
    forces.force = Eigen::Array2Xd::NullaryExpr(2, n, [&] { return 50 * u(rng); });
    forces.torque = Eigen::ArrayXd::NullaryExpr(n, [&] { return 20 * u(rng); });
  }
};

// Segments of both species blocks per thread, as the pair loop's owners would be (not at whole
// Philox pairs).
void set_owned_ranges(Disks& d, int threads) {
  OwnedRanges& r = d.forces.ranges;
  r.threads = threads;
  r.disks = d.particles.size();
  r.block_start = {0, 500, r.disks};
  r.bounds.clear();
  for (int b = 0; b < 2; ++b)
    for (int t = 0; t <= threads; ++t)
      r.bounds.push_back(r.block_start[b] +
                         (r.block_start[b + 1] - r.block_start[b]) * t / threads);
}

} // namespace

TEST_CASE("half_kick_and_agitation gives the bits of half_kick then apply_agitation (1, 2 and 3 "
          "threads, owned ranges or not, uniform and Gaussian noise)",
          "[steppers][threads]") {
  const double h = 5e-4;
  const int threads = GENERATE(1, 2, 3);
  const bool owned = GENERATE(false, true);
  const Noise noise = GENERATE(Noise::uniform, Noise::gaussian);
  use_threads(ThreadChoice{threads, "test"});
  Disks reference, fused;
  if (owned)
    for (Disks* d : {&reference, &fused})
      set_owned_ranges(*d, threads);
  const Agitation agitation{.gamma = 1.3, .Gamma = 43.4, .seed = 99, .noise = noise};
  half_kick(reference.state, reference.particles, reference.forces, h);
  apply_agitation(agitation, reference.particles, reference.state.step, h, reference.state.velocity,
                  &reference.forces.ranges);
  half_kick_and_agitation(fused.state, fused.particles, fused.forces, h, agitation);
  use_threads(ThreadChoice{1, "test"});
  int different_v = 0, different_w = 0;
  for (int i = 0; i < reference.particles.size(); ++i) {
    different_v += (fused.state.velocity.col(i) != reference.state.velocity.col(i)).any();
    different_w += fused.state.omega[i] != reference.state.omega[i];
  }
  CHECK(different_v == 0);
  CHECK(different_w == 0);
  // The kick changed every velocity (not a pass that did nothing on both sides).
  CHECK((fused.state.velocity != Disks().state.velocity).all());
}

// Reference: the disks whose new position (after the kick and drift) lies farther than
// sqrt(limit2) from the reference, counted one by one here; with no reference, 0. On 1, 2 and 3
// threads, with the pair loop's owned ranges and without.
TEST_CASE("half_kick_and_drift counts the disks beyond the skin check at their new positions "
          "(1, 2 and 3 threads, owned ranges or not)",
          "[steppers][neighbours][threads]") {
  const double h = 0.01;
  const int threads = GENERATE(1, 2, 3);
  const bool owned = GENERATE(false, true);
  use_threads(ThreadChoice{threads, "test"});
  Disks disks;
  if (owned) set_owned_ranges(disks, threads);
  const int n = disks.particles.size();
  // Reference positions scattered about the start, so that about half the disks end up beyond.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  const Eigen::Array2Xd reference =
      disks.state.position + Eigen::Array2Xd::NullaryExpr(2, n, [&] { return u(rng); });
  const SkinCheck check{reference.data(), 0.15 * 0.15};
  Disks plain = disks;
  const long beyond = half_kick_and_drift(disks.state, disks.particles, disks.forces, h, check);
  CHECK(half_kick_and_drift(plain.state, plain.particles, plain.forces, h) == 0);
  use_threads(ThreadChoice{1, "test"});
  long expected = 0;
  for (int d = 0; d < n; ++d)
    expected +=
        (disks.state.position.col(d) - reference.col(d)).matrix().squaredNorm() > 0.15 * 0.15;
  CHECK(beyond == expected);
  CHECK(expected > n / 4);
  CHECK(expected < n);
  CHECK((plain.state.position == disks.state.position).all()); // the count changes nothing
}
