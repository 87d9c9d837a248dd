#include "src/protocols/calibrate.hpp"

#include "integrators/stepper.hpp"
#include "models/make_model.hpp"
#include "src/core/errors.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace granudiff {

namespace {
double temperature_of(const State& s, const Model& m) {
  const double mv2 = (s.velocity.colwise().squaredNorm() * m.particles().mass.transpose()).sum();
  return 0.5 * mv2 / s.size();
}

std::string fmt(const char* format, double a, double b = 0, double c = 0, double d = 0) {
  char buffer[256];
  std::snprintf(buffer, sizeof buffer, format, a, b, c, d);
  return buffer;
}
} // namespace

void set_kick_strength(Simulation& sim, double Gamma) {
  sim.scene.agitation->Gamma = Gamma;
  sim.model = make_model(sim.scene);
  sim.stepper = make_stepper(sim.scene.integrator);
  sim.model->refresh_pairs(sim.state); // carries the histories into the new list
}

CalibrationResult calibrate_temperature(Simulation& sim,
                                        const std::function<void(const std::string&)>& progress) {
  const Scene& sc = sim.scene;
  const CalibrationParams& c = *sc.agitation->calibration;
  const double target = c.temperature, tol = c.tolerance;
  const double dt = sc.integrator.dt;
  const std::int64_t discard = static_cast<std::int64_t>(std::ceil(3 / (sc.agitation->gamma * dt)));
  CalibrationResult r;
  r.temperature_target = target;
  r.Gamma_initial = 4 * sc.mass * sc.agitation->gamma * target;
  double Gamma = r.Gamma_initial;
  std::int64_t done = 0;

  auto fail_if_too_long = [&](double T, double se) {
    if (done <= c.max_steps) return;
    throw InputError("agitation.temperature", fmt("%g", target),
                     fmt("not reached: the calibration did not converge within "
                         "agitation.calibration_max_steps = %.0f steps (last T = %.5g +- %.2g "
                         "at Gamma = %.5g); raise it or agitation.calibration_tolerance",
                         double(c.max_steps), T, se, Gamma));
  };
  // Advances `steps` steps, checking stability and sampling T at every check.
  auto advance = [&](std::int64_t steps, std::vector<double>* samples) {
    for (std::int64_t k = 0; k < steps; ++k) {
      sim.stepper->step(sim.state, *sim.model);
      ++done;
      if (done % sc.check_every != 0) continue;
      check_stable(sim, sim.state.step);
      if (samples) samples->push_back(temperature_of(sim.state, *sim.model));
    }
  };

  bool warmed = c.warmup == 0;
  int within = 0; // consecutive rounds within the tolerance
  while (true) {
    if (Gamma > c.Gamma_max)
      throw InputError("agitation.temperature", fmt("%g", target),
                       fmt("not reachable: it needs Gamma > agitation.Gamma_max = %g (Gamma "
                           "would be %.4g); dissipation (agitation.gamma, contact.gamma_n) "
                           "swallows the agitation",
                           c.Gamma_max, Gamma));
    set_kick_strength(sim, Gamma);
    ++r.rounds;
    // After the warm-up a change of Gamma is small, but the structure answers it slowly (in the
    // demo packing T first undershoots, then recovers over ~15 / gamma): discard more.
    advance(warmed ? std::max(discard, c.warmup / 5) : discard, nullptr);
    fail_if_too_long(NAN, NAN);
    std::vector<double> blocks;
    double mean = 0, se = INFINITY;
    while (true) {
      std::vector<double> samples;
      advance(c.block, &samples);
      double m = 0;
      for (double v : samples)
        m += v / samples.size();
      blocks.push_back(m);
      const double k = blocks.size();
      mean = 0;
      for (double v : blocks)
        mean += v / k;
      double var = 0;
      for (double v : blocks)
        var += (v - mean) * (v - mean);
      se = k > 1 ? std::sqrt(var / (k - 1) / k) : INFINITY;
      fail_if_too_long(mean, se);
      if (blocks.size() < 5) continue;
      if (se <= tol * target / 3 || std::abs(mean - target) > 3 * se + tol * target) break;
    }
    const bool ok = std::abs(mean / target - 1) <= tol && se <= tol * target / 3;
    within = ok && warmed ? within + 1 : 0;
    if (progress)
      progress(
          fmt("  calibration round %.0f: Gamma %.6g -> T %.5g +- %.2g", r.rounds, Gamma, mean, se) +
          fmt(" over %.0f blocks", double(blocks.size())) +
          (within == 1 ? " (within tolerance)" : "") +
          (within == 2 ? " (within tolerance again: frozen)" : ""));
    r.temperature = mean;
    r.temperature_error = se;
    Gamma *= std::clamp(target / mean, 0.25, 4.0);
    if (within == 2) break;
    if (!warmed && std::abs(mean / target - 1) <= 3 * tol) {
      // Close to the target: let the structure age at about the right temperature (a packing
      // near jamming keeps relaxing long after its kinetic energy has), unmeasured.
      set_kick_strength(sim, Gamma);
      advance(c.warmup, nullptr);
      fail_if_too_long(mean, se);
      warmed = true;
      if (progress)
        progress(fmt("  calibration warm-up: %.0f steps at Gamma %.6g", double(c.warmup), Gamma));
    }
  }
  if (Gamma > c.Gamma_max)
    throw InputError("agitation.temperature", fmt("%g", target),
                     fmt("not reachable: it needs Gamma > agitation.Gamma_max = %g", c.Gamma_max));
  set_kick_strength(sim, Gamma);
  r.Gamma = Gamma;
  r.equilibration_steps = done;
  r.equilibration_time = done * dt;
  return r;
}

} // namespace granudiff
