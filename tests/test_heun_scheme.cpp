// The stochastic Heun stepper (integrators/stochastic_heun.cpp) against its scheme written out
// here from the header's equations, step by step through the Model's interface, with every stage
// materialised: the predictor's histories s~ = s + h v_t(y^n) and the corrected ones
// s^n + (h/2) (v_t(y^n) + v_t(y~)) written into the states before they are evaluated, the list
// refreshed, the end evaluation committed. The stepper forms those histories inside its
// evaluations (Forces::history_step) and writes them only before a list rebuild; this test runs a
// hard-kicked packing with a small skin, so that both kinds of step occur, on 1, 2 and 3 threads.
// Tolerance: none, the same bits for positions, velocities, spins and histories (the same
// expressions, in the same order).
#include "integrators/stepper.hpp"
#include "models/agitation.hpp"
#include "src/core/threads.hpp"
#include "src/run/run_scene.hpp"
#include "src/scene/scene.hpp"
#include "tests/problems/kicked_packing.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <string>

using namespace granudiff;

namespace {

// One step of the scheme of integrators/stochastic_heun.hpp, from `start`, the evaluation at
// y^n (carried, its history committed), which it leaves as the evaluation at y^{n+1}.
void heun_step(State& y, Model& model, double h, Forces& start) {
  const Particles& p = model.particles();
  const Agitation& a = *model.agitation();
  const int n = y.size();
  Eigen::Array2Xd kick;
  set_kicks(a, p, y.step, h, 1.0, kick);
  State pred = y;
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < 2; ++c) {
      pred.position(c, i) = y.position(c, i) + h * y.velocity(c, i);
      pred.velocity(c, i) =
          y.velocity(c, i) + h * (start.force(c, i) * p.inv_mass[i] - a.gamma * y.velocity(c, i));
      pred.velocity(c, i) += kick(c, i);
    }
  for (int i = 0; i < n; ++i)
    pred.omega[i] = y.omega[i] + h * start.torque[i] * p.inv_inertia[i];
  for (std::size_t k = 0; k < y.history.size(); ++k)
    pred.history[k] = y.history[k] + h * start.slip_rate[k];
  pred.time = y.time + h;
  pred.step = y.step + 1;
  Forces predicted;
  predicted.want_history = false;
  model.evaluate(pred, 0.0, predicted);
  const double half = 0.5 * h;
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < 2; ++c) {
      y.position(c, i) += half * (y.velocity(c, i) + pred.velocity(c, i));
      y.velocity(c, i) +=
          half * ((start.force(c, i) * p.inv_mass[i] - a.gamma * y.velocity(c, i)) +
                  predicted.force(c, i) * p.inv_mass[i] - a.gamma * pred.velocity(c, i));
      y.velocity(c, i) += kick(c, i);
    }
  for (int i = 0; i < n; ++i)
    y.omega[i] += half * (start.torque[i] + predicted.torque[i]) * p.inv_inertia[i];
  for (std::size_t k = 0; k < y.history.size(); ++k)
    y.history[k] += half * (start.slip_rate[k] + predicted.slip_rate[k]);
  y.time += h;
  ++y.step;
  model.refresh_pairs(y);
  model.evaluate(y, 0.0, start);
  commit_history(y, start);
}

} // namespace

TEST_CASE(
    "heun: 60 steps of a kicked packing with list rebuilds give the bits of the scheme written "
    "out with materialised stage histories (1, 2 and 3 threads)",
    "[steppers][threads]") {
  const int threads = GENERATE(1, 2, 3);
  CAPTURE(threads);
  use_threads(ThreadChoice{threads, "test"});
  // The kicked packing (tests/problems/kicked_packing.hpp) with 400 disks at phi = 0.5 (enough
  // for the threaded per-disk passes) and a small skin: a list build every few steps.
  const Scene scene =
      parse_scene(test::kKickedPacking, {"system.n=400", "system.box=[30.5, 30.5]",
                                         "integrator.stepper=\"heun\"", "neighbours.skin=0.02"});
  Simulation stepped = build_simulation(scene), written = build_simulation(scene);
  // Moving from the start (random placement starts at rest): speeds up to 4.
  for (Simulation* sim : {&stepped, &written})
    for (int i = 0; i < sim->state.size(); ++i)
      for (int c = 0; c < 2; ++c)
        sim->state.velocity(c, i) = 4 * std::sin(1.3 * i + 2.1 * c);
  const double h = 5e-4;
  // The written scheme's carried evaluation, primed as the stepper primes its own.
  written.model->refresh_pairs(written.state);
  Forces start;
  written.model->evaluate(written.state, 0.0, start);
  commit_history(written.state, start);
  const long builds_before = stepped.model->neighbour_builds();
  long touching_steps = 0;
  for (int s = 0; s < 60; ++s) {
    stepped.stepper->step(stepped.state, *stepped.model);
    heun_step(written.state, *written.model, h, start);
    touching_steps += start.contacts > 0;
  }
  use_threads(ThreadChoice{1, "test"});
  const long builds = stepped.model->neighbour_builds() - builds_before;
  CAPTURE(builds, touching_steps);
  REQUIRE(builds >= 5);                          // steps with a rebuild
  REQUIRE(builds <= 50);                         // and steps without
  REQUIRE(stepped.state.size() >= kParallelMin); // the threaded passes run
  REQUIRE(touching_steps == 60);                 // with contacts (histories) throughout
  REQUIRE(written.model->neighbour_builds() == stepped.model->neighbour_builds());
  CHECK((stepped.state.position == written.state.position).all());
  CHECK((stepped.state.velocity == written.state.velocity).all());
  CHECK((stepped.state.omega == written.state.omega).all());
  CHECK(stepped.state.history == written.state.history);
}
