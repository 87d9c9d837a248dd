#pragma once
// Calibration of the kick strength Gamma to a target temperature (agitation.temperature): the
// equilibration stage of a calibrated run. Production (run_simulation afterwards) is then the
// plain SDE with Gamma frozen: no feedback acts during it.
//
// T = m<v^2>/2 per disk is sampled every run.check_every steps. Gamma starts at the free-disk
// value Gamma_0 = 4 m gamma T* (models/agitation.hpp). Then, in rounds at fixed Gamma:
//   1. discard ceil(3 / (gamma dt)) steps (the kinetic energy relaxes at rate 2 gamma or faster,
//      so the memory of the previous Gamma has decayed to e^{-6}); after the warm-up below,
//      max(that, warmup / 5) steps: the structure of a packing near jamming answers even a small
//      change of Gamma slowly (measured in the demo packing: T undershoots for ~5 / gamma and
//      recovers over ~15 / gamma);
//   2. measure blocks of agitation.calibration_block steps, block means T_k, until, after at
//      least 5 blocks, the standard error se = sd(T_k)/sqrt(K) of their mean T is below
//      tol T* / 3 (tol = agitation.calibration_tolerance), or T is off the target by more than
//      3 se + tol T* (clearly off: no need to measure it more precisely);
//   3. Gamma <- Gamma T* / T (Newton's step for T proportional to Gamma, exact for free disks and
//      nearly so with collisions), limited to a factor 4.
// The first time |T / T* - 1| <= 3 tol, agitation.calibration_warmup steps are run unmeasured
// at the updated Gamma: a packing near jamming keeps ageing (its T drifts by several per cent
// over ~100 / gamma) long after the kinetic energy has relaxed. After the warm-up, two
// consecutive rounds with |T / T* - 1| <= tol and se <= tol T* / 3 end the calibration, the
// second one's Newton step included; the frozen Gamma thus carries a relative statistical error
// of about tol / 3. Errors (InputError naming agitation.temperature, exit 2): Gamma above
// agitation.Gamma_max (dissipation swallows the agitation), or no convergence within
// agitation.calibration_max_steps. An unstable run throws UnstableRun (exit 3) as in a run.
#include "src/run/simulation.hpp"

#include <cstdint>
#include <functional>
#include <string>

namespace granudiff {

struct CalibrationResult {
  double temperature_target = 0;
  double Gamma_initial = 0; // the free-disk guess
  double Gamma = 0;         // calibrated, frozen for production
  // The last round's measurement (at the Gamma before the last Newton step): mean and standard
  // error of the block means.
  double temperature = 0, temperature_error = 0;
  std::int64_t equilibration_steps = 0;
  double equilibration_time = 0;
  int rounds = 0;
};

// Runs the equilibration on sim.state, then installs the calibrated Gamma: sim.model and
// sim.stepper are rebuilt with it and sim.scene.agitation->Gamma set. `progress` (may be
// empty) gets one line per round.
CalibrationResult calibrate_temperature(Simulation& sim,
                                        const std::function<void(const std::string&)>& progress);

// Installs `Gamma` in sim (new model and stepper; the state, pair list and histories are kept).
void set_kick_strength(Simulation& sim, double Gamma);

} // namespace granudiff
