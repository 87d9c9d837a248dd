// The run-time stability check (src/run/stability.hpp) against linear theory and on correct runs.
//
// Reference 1, linear theory: velocity Verlet on x'' = -K x is stable exactly for
// h < 2 / omega_max, omega_max^2 the largest eigenvalue of K (leapfrog's stability interval).
// A jammed frictionless, undamped packing at rest, perturbed by velocities of 1e-7, is such a
// linear system; K is its Hessian, computed here by central differences of the model's forces
// (brute force, independent of the pair loop's stiffness). Bisection on dt with the guard as the
// judge must bracket 2 / omega_max within its resolution (0.1%) plus the finite-difference error
// (1e-6 relative).
// Reference 2, a correct run does not trip: the elastic head-on impacts of the study (relative
// speed 40, repeated across a periodic box, ~90 impacts) at the dt the guard suggests keep their
// energy within the linear shadow-energy bound 1 / (1 - (omega_max dt / 2)^2) (1.03 there), far
// below the trip factor 4; the perturbed packing at 0.98 of its limit runs 40000 steps untripped.
#include "integrators/stability_limits.hpp"
#include "models/normal_hertz.hpp"
#include "src/core/errors.hpp"
#include "src/protocols/compress.hpp"
#include "src/run/run_scene.hpp"
#include "src/run/stability.hpp"
#include "src/scene/scene.hpp"

#include <Eigen/Dense>
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

using namespace granudiff;

namespace {

const std::string kPacking = "[system]\nn = 32\nphi = 0.88\n[contact]\nmu = 0.0\ngamma_n = 0.0\n"
                             "[run]\nsteps = 10\nseed = 5\n";

std::string with_dt(double dt) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "integrator.dt=%.17g", dt);
  return buffer;
}

// Largest eigenvalue of the mass-weighted Hessian of the packing's elastic energy.
double omega_max(const Simulation& sim) {
  const int n = sim.state.size();
  const double eps = 1e-7;
  Eigen::MatrixXd hessian(2 * n, 2 * n);
  for (int k = 0; k < 2 * n; ++k) {
    Forces plus, minus;
    State s = sim.state;
    s.position(k % 2, k / 2) += eps;
    sim.model->evaluate(s, 0.0, plus);
    s.position(k % 2, k / 2) -= 2 * eps;
    sim.model->evaluate(s, 0.0, minus);
    for (int m = 0; m < 2 * n; ++m)
      hessian(m, k) = -(plus.force(m % 2, m / 2) - minus.force(m % 2, m / 2)) / (2 * eps);
  }
  const Eigen::MatrixXd symmetric = 0.5 * (hessian + hessian.transpose());
  const double mass = sim.model->particles().mass[0];
  return std::sqrt(
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(symmetric / mass).eigenvalues().maxCoeff());
}

// Runs `steps` steps of the packing, perturbed, at dt; true when the guard throws.
bool trips(const PackingRecord& packing, double dt, int steps) {
  const Scene scene = parse_scene(kPacking, SceneEdits{with_dt(dt)});
  Simulation sim = build_simulation(scene, &packing);
  for (int i = 0; i < sim.state.size(); ++i)
    sim.state.velocity.col(i) << 1e-7 * std::sin(1.0 + i), 1e-7 * std::cos(2.0 + 3 * i);
  StabilityGuard guard(sim);
  try {
    for (int s = 1; s <= steps; ++s) {
      sim.stepper->step(sim.state, *sim.model);
      if (s % 100 == 0) guard.check(sim, s);
    }
  } catch (const UnstableRun&) {
    return true;
  }
  return false;
}

} // namespace

TEST_CASE("verlet's limit on a jammed packing at rest is the linear 2 / omega_max") {
  const Scene scene = parse_scene(kPacking, SceneEdits{});
  const PreparedPacking prepared = prepare_packing(packing_params(scene), *scene.phi, {});
  const Simulation sim = build_simulation(scene, &prepared.record);
  const double limit = 2 / omega_max(sim);
  INFO("2 / omega_max = " << limit);
  double lo = 0.95 * limit, hi = 1.04 * limit;
  REQUIRE_FALSE(trips(prepared.record, lo, 4000));
  REQUIRE(trips(prepared.record, hi, 4000));
  for (int k = 0; k < 7; ++k) { // resolution 0.09 / 128 < 0.1%
    const double mid = 0.5 * (lo + hi);
    (trips(prepared.record, mid, 4000) ? hi : lo) = mid;
  }
  INFO("measured bracket [" << lo << ", " << hi << "]");
  CHECK(lo <= limit * (1 + 1e-6));
  CHECK(hi >= limit * (1 - 1e-6));
  // A correct run just below the limit stays untripped for long.
  CHECK_FALSE(trips(prepared.record, 0.98 * limit, 40000));
}

TEST_CASE("repeated elastic impacts at the suggested dt do not trip the energy check") {
  // The study's scene "two-disk v=40 elastic": head-on at relative speed 40, periodic 10 x 10.
  const double v = 40, m_eff = 0.5, kn = 2e5;
  const double dt = kSuggestedFraction * stepper_traits(StepperKind::verlet).stability_limit *
                    HertzNormal{kn}.collision_time(m_eff, v);
  const std::string text =
      "[system]\nn = 2\nbox = [10.0, 10.0]\n[contact]\nkn = 2e5\nmu = 0.1\ngamma_n = 0.0\n"
      "[initial]\nposition = [[4.0, 5.0], [5.3, 5.0]]\nvelocity = [[20.0, 0.0], [-20.0, 0.0]]\n"
      "[run]\nsteps = 10\n";
  const Scene scene = parse_scene(text, SceneEdits{with_dt(dt)});
  Simulation sim = build_simulation(scene);
  StabilityGuard guard(sim);
  const double e0 = total_energy(sim);
  double largest = e0;
  const int steps = static_cast<int>(20.0 / dt); // about 90 impacts
  for (int s = 1; s <= steps; ++s) {
    sim.stepper->step(sim.state, *sim.model);
    if (s % 10 == 0) {
      REQUIRE_NOTHROW(guard.check(sim, s));
      largest = std::max(largest, total_energy(sim));
    }
  }
  // The shadow energy of linear Verlet: the measured energy of an oscillation at omega h stays
  // within 1 / (1 - (omega h / 2)^2) of the conserved one; omega = omega_max of the impact.
  const double omega = HertzNormal{kn}.impact_frequency(m_eff, v), x = omega * dt / 2;
  INFO("dt " << dt << ", largest energy / start " << largest / e0 << ", linear bound "
             << 1 / (1 - x * x));
  CHECK(largest < e0 / (1 - x * x));
}
