#pragma once
// Calibration of the kick strength Gamma to a target temperature (agitation.temperature): the
// equilibration stage of a calibrated run, a phase of the run (src/run/run_scene.cpp), after
// which production is the plain SDE with Gamma frozen: no feedback acts during it.
//
// T = m<v^2>/2 per disk is sampled at every absolute step that is a multiple of
// run.check_every. Gamma starts at the free-disk value Gamma_0 = 4 m gamma T*
// (models/agitation.hpp). Then, in rounds at fixed Gamma:
//   1. discard ceil(3 / (gamma dt)) steps (the kinetic energy relaxes at rate 2 gamma or faster,
//      so the memory of the previous Gamma has decayed to e^{-6}); after the warm-up below,
//      max(that, warmup / 5) steps: the structure of a packing near jamming answers even a small
//      change of Gamma slowly (measured in the demo packing: T undershoots for ~5 / gamma and
//      recovers over ~15 / gamma);
//   2. measure blocks of agitation.calibration_block steps, block means T_k, until, after at
//      least 5 blocks, the standard error se = sd(T_k)/sqrt(K) of their mean T is below
//      tol T* / 3 (tol = agitation.calibration_tolerance), or T is off the target by more than
//      3 se + tol T* (clearly off: no need to measure it more precisely);
//   3. a round with |T / T* - 1| <= tol and se <= tol T* / 3 after the warm-up is "within";
//      two consecutive rounds within end the calibration, and Gamma is frozen at the value the
//      second of them measured (a measured Gamma, never an untested Newton step);
//   4. otherwise Gamma <- Gamma T* / T (Newton's step for T proportional to Gamma, exact for free
//      disks and nearly so with collisions), limited to a factor 4.
// The first time |T / T* - 1| <= 3 tol, agitation.calibration_warmup steps are run unmeasured
// at the updated Gamma: a packing near jamming keeps ageing (its T drifts by several per cent
// over ~100 / gamma) long after the kinetic energy has relaxed.
// Errors (InputError naming agitation.temperature, exit 2): Gamma above agitation.Gamma_max
// (dissipation swallows the agitation), or no convergence within agitation.calibration_max_steps.
//
// The calibration is a state machine advanced once per step (after_step), so that a checkpoint
// can be taken at any step and a resumed run continues inside it (save / load).
#include "src/core/archive.hpp"
#include "src/core/state.hpp"
#include "src/scene/calibration_params.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace granudiff {

struct CalibrationResult {
  double temperature_target = 0;
  double Gamma_initial = 0; // the free-disk guess
  double Gamma = 0;         // calibrated, frozen for production
  // The last round's measurement, at the frozen Gamma: mean and standard error of block means.
  double temperature = 0, temperature_error = 0;
  std::int64_t equilibration_steps = 0;
  double equilibration_time = 0;
  int rounds = 0;
};

class Calibration {
public:
  // `mass`: of every disk; dt and check_every: the run's.
  Calibration(const CalibrationParams& params, double gamma, double mass, double dt,
              std::int64_t check_every);

  // The kick strength the next step must run at.
  double Gamma() const { return Gamma_; }
  bool done() const { return done_; }
  // After every step of the stage, with the state that step returned; returns done(). Lines of
  // progress (one per round) go to `log` when it is set.
  bool after_step(const State& state, const std::vector<double>& mass,
                  const std::function<void(const std::string&)>& log);
  CalibrationResult result() const;

  void save(Archive& out) const;
  void load(const Archive& in);

private:
  enum Phase : std::int64_t { discard = 0, measure = 1, warmup = 2 };
  void start_round();
  void end_round(const std::function<void(const std::string&)>& log);
  void fail_if_too_long(double T, double se) const;

  CalibrationParams p_;
  double dt_;
  std::int64_t check_every_, discard_;
  CalibrationResult r_;
  double Gamma_;
  std::int64_t phase_ = discard, left_ = 0, in_block_ = 0, done_steps_ = 0;
  bool warmed_, done_ = false;
  std::int64_t within_ = 0;
  std::vector<double> blocks_, samples_; // block means of this round; samples of this block
};

} // namespace granudiff
