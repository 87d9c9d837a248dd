// Calibration of Gamma to a target temperature (src/protocols/calibrate.hpp), then production with
// Gamma frozen.
//
// References:
//  - free disks (exact discrete): under v <- exp(-gamma dt) v + sqrt(Gamma dt) R / m a free disk
//    has T = m<v^2>/2 = Gamma dt / (2 m (1 - exp(-2 gamma dt))) (models/agitation.hpp), so the
//    Gamma for a target T* is Gamma* = 2 m T* (1 - exp(-2 gamma dt)) / dt; at gamma dt = 0.1 it
//    is 9.4% below the free-disk guess 4 m gamma T* the calibration starts from. The calibrated
//    Gamma carries a relative statistical error of about tol / 3 (1 sigma): asserted within tol.
//  - a collisional packing (no closed form): the production run, a fixed SDE, must have the
//    target T within 3 of its own standard errors; the calibration's error (tol / 3 = 0.67% at
//    tol = 0.02, 1 sigma) is kept below the production's standard error (about 1% here) by the
//    choice of the production length. Gamma frozen: the production trajectory is bit for bit
//    the one of a plain run with agitation.Gamma set to the calibrated value.
//  - unreachable targets are errors, never endless runs.
#include "src/core/errors.hpp"
#include "src/io/packing_file.hpp"
#include "src/protocols/calibrate.hpp"
#include "src/protocols/compress.hpp"
#include "src/run/run_scene.hpp"
#include "src/run/simulation.hpp"
#include "src/scene/scene.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>

using namespace granudiff;
namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

// Point-like disks (R = 1e-6) on a square lattice of spacing 20 in a periodic box: they diffuse by
// about 10 over a calibration but practically never touch (about 1e-3 encounters expected), and a
// touch would be a soft elastic contact (Kn = 1, mu = gamma_n = 0), which conserves the kinetic
// energy anyway.
// `strength`: the [agitation] line that sets the kicks ("temperature = ..." or "Gamma = ...").
std::string free_disks(double gamma, double dt, const std::string& strength,
                       const std::string& extra) {
  const int side = 16;
  const double spacing = 20;
  std::ostringstream t;
  t.precision(17);
  t << "[system]\nn = " << side * side << "\nbox = [" << side * spacing << ", " << side * spacing
    << "]\nradii = [1e-6, 1e-6]\n[contact]\nkn = 1.0\nmu = 0.0\ngamma_n = 0.0\n[agitation]\ngamma "
       "= "
    << gamma << "\n"
    << strength << "\n"
    << extra << "[initial]\nposition = [";
  for (int k = 0; k < side * side; ++k)
    t << (k ? ", " : "") << "[" << (k % side + 0.5) * spacing << ", " << (k / side + 0.5) * spacing
      << "]";
  t << "]\n[integrator]\ndt = " << dt << "\n[run]\nsteps = 0\nseed = 5\ncheck_every = 10\n";
  return t.str();
}

} // namespace

TEST_CASE("calibration: free disks reach the exact discrete Gamma", "[calibration]") {
  const double gamma = 2, dt = 0.05, target = 0.3, tol = 0.01; // gamma dt = 0.1
  const Scene scene = parse_scene(
      free_disks(gamma, dt, "temperature = 0.3",
                 "calibration_tolerance = 0.01\ncalibration_block = 100\ncalibration_warmup = 0\n"),
      {}, "calibration test");
  Simulation sim = build_simulation(scene);
  const CalibrationResult r = calibrate_temperature(scene, sim, {});
  const double exact = 2 * target * (1 - std::exp(-2 * gamma * dt)) / dt;
  INFO("calibrated Gamma " << r.Gamma << ", exact " << exact << ", guess " << r.Gamma_initial
                           << ", rounds " << r.rounds << ", steps " << r.equilibration_steps);
  CHECK(r.Gamma_initial == Approx(4 * gamma * target));
  CHECK(r.rounds >= 3); // the guess is 9.4% off: one correction, then two confirming rounds
  CHECK(r.Gamma == Approx(exact).epsilon(tol));
  CHECK(sim.model->agitation()->Gamma == r.Gamma); // installed on the live model

  // Gamma frozen: from the state where the calibration ended, a plain simulation with
  // agitation.Gamma = the calibrated value (model and stepper rebuilt, their state carried over)
  // follows the calibrated simulation bit for bit: no feedback is left acting.
  std::ostringstream g;
  g.precision(17);
  g << r.Gamma;
  const Scene plain_scene =
      parse_scene(free_disks(gamma, dt, "Gamma = " + g.str(), ""), {}, "plain");
  Simulation plain = restore_simulation(plain_scene.model_params(), plain_scene.integrator,
                                        sim.model->box(), sim.state);
  Archive model, stepper;
  sim.model->save(model);
  sim.stepper->save(stepper);
  plain.model->load(model);
  plain.stepper->load(stepper);
  REQUIRE(plain.model->agitation()->Gamma == r.Gamma);
  for (int k = 0; k < 2000; ++k) {
    sim.stepper->step(sim.state, *sim.model);
    plain.stepper->step(plain.state, *plain.model);
  }
  CHECK((plain.state.position == sim.state.position).all());
  CHECK((plain.state.velocity == sim.state.velocity).all());
}

TEST_CASE("calibration: production of a collisional packing hits the target T with Gamma frozen",
          "[calibration]") {
  const fs::path dir = fs::temp_directory_path() / "granudiff_test_calibration";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string file = (dir / "p.h5").string();
  // 100 disks at phi = 0.7: a dense fluid under agitation, collisions dissipate most of the input
  // (the calibrated Gamma is several times the free-disk guess).
  const Scene prep = parse_scene("[system]\nn = 100\nphi = 0.7\n[run]\nseed = 9\n", {},
                                 "calibration test", ScenePurpose::prepare);
  const PreparedPacking p = prepare_packing(packing_params(prep), *prep.phi, {});
  write_packing(file, p.record, p.log, prep.resolved);

  const double target = 1.5;
  const std::string base = "[system]\nn = 100\nphi = 0.7\n[initial]\nfrom = \"" + file +
                           "\"\n[run]\nsteps = 600000\nseed = 4\n[agitation]\ngamma = 1.0\n";
  const Scene scene = parse_scene(base + "temperature = 1.5\ncalibration_tolerance = 0.02\n"
                                         "calibration_warmup = 20000\n",
                                  {}, "calibration test");
  RunOptions options;
  const RunResult run = run_scene(scene, options);
  REQUIRE(run.calibration);
  const CalibrationResult& r = *run.calibration;
  const MeanError T = run.thermo.temperature;
  INFO("Gamma " << r.Gamma << " (guess " << r.Gamma_initial << "), equilibration "
                << r.equilibration_steps << " steps, production T " << T.mean << " +- " << T.error);
  CHECK(r.Gamma > 1.5 * r.Gamma_initial); // collisions do dissipate
  // Reference: the calibration's contract (src/protocols/calibrate.hpp): its last round, at the
  // frozen Gamma, measured T within tol of the target with a block error at most tol T* / 3
  // (tol = 0.02). Production at that Gamma is the same stationary SDE, so its T agrees with that
  // measurement within 3 combined block errors (independent stretches of one process; the
  // production, 600000 steps, is long enough for its error to be below the calibration's).
  const double tol = 0.02;
  INFO("calibration's last round: T " << r.temperature << " +- " << r.temperature_error);
  CHECK(std::abs(r.temperature / target - 1) <= tol);
  CHECK(r.temperature_error <= tol * target / 3);
  CHECK(T.error > 0);
  CHECK(std::abs(T.mean - r.temperature) <
        3 * std::sqrt(T.error * T.error + r.temperature_error * r.temperature_error));
  CHECK(run.Gamma == r.Gamma); // production ran at the frozen Gamma
  CHECK(!run.temperature_outside_tolerance);
  CHECK(run.first_step == r.equilibration_steps);

  fs::remove_all(dir);
}

TEST_CASE("calibration: an unreachable target is an error naming the cause", "[calibration]") {
  const auto error_of = [](const std::string& extra) -> std::string {
    const Scene scene = parse_scene(free_disks(2, 0.05, "temperature = 0.3", extra), {}, "c");
    Simulation sim = build_simulation(scene);
    try {
      calibrate_temperature(scene, sim, {});
    } catch (const InputError& e) {
      return e.what();
    }
    return "(no error thrown)";
  };
  // The guess 4 m gamma T = 2.4 already exceeds the bound.
  CHECK_THAT(error_of("Gamma_max = 1.0\n"), Contains("agitation.temperature = 0.3") &&
                                                Contains("agitation.Gamma_max = 1") &&
                                                Contains("swallows the agitation"));
  // Too short to converge.
  CHECK_THAT(error_of("calibration_block = 100\ncalibration_max_steps = 300\n"),
             Contains("agitation.temperature = 0.3") &&
                 Contains("agitation.calibration_max_steps = 300"));
}
