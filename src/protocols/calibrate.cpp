#include "src/protocols/calibrate.hpp"

#include "src/core/block_stats.hpp"
#include "src/core/errors.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace granudiff {

namespace {
std::string fmt(const char* format, double a, double b = 0, double c = 0, double d = 0) {
  char buffer[256];
  std::snprintf(buffer, sizeof buffer, format, a, b, c, d);
  return buffer;
}
} // namespace

Calibration::Calibration(const CalibrationParams& params, double gamma, double mass, double dt,
                         std::int64_t check_every)
    : p_(params), dt_(dt), check_every_(check_every),
      discard_(static_cast<std::int64_t>(std::ceil(3 / (gamma * dt)))),
      warmed_(params.warmup == 0) {
  r_.temperature_target = p_.temperature;
  r_.Gamma_initial = 4 * mass * gamma * p_.temperature;
  Gamma_ = r_.Gamma_initial;
  start_round();
}

void Calibration::start_round() {
  if (Gamma_ > p_.Gamma_max)
    throw InputError("agitation.temperature", fmt("%g", p_.temperature),
                     fmt("not reachable: it needs Gamma > agitation.Gamma_max = %g (Gamma "
                         "would be %.4g); dissipation (agitation.gamma, contact.gamma_n) "
                         "swallows the agitation",
                         p_.Gamma_max, Gamma_));
  ++r_.rounds;
  // After the warm-up a change of Gamma is small, but the structure answers it slowly: discard
  // more.
  phase_ = discard;
  left_ = warmed_ ? std::max(discard_, p_.warmup / 5) : discard_;
  blocks_.clear();
  samples_.clear();
  in_block_ = 0;
}

void Calibration::fail_if_too_long(double T, double se) const {
  if (done_steps_ <= p_.max_steps) return;
  throw InputError("agitation.temperature", fmt("%g", p_.temperature),
                   fmt("not reached: the calibration did not converge within "
                       "agitation.calibration_max_steps = %.0f steps (last T = %.5g +- %.2g "
                       "at Gamma = %.5g); raise it or agitation.calibration_tolerance",
                       double(p_.max_steps), T, se, Gamma_));
}

bool Calibration::after_step(const State& state, const std::vector<double>& mass,
                             const std::function<void(const std::string&)>& log) {
  ++done_steps_;
  if (phase_ == discard || phase_ == warmup) {
    if (--left_ > 0) return false;
    fail_if_too_long(NAN, NAN);
    if (phase_ == warmup) {
      start_round();
    } else {
      phase_ = measure;
    }
    return false;
  }
  if (state.step % check_every_ == 0) {
    double mv2 = 0;
    for (int i = 0; i < state.size(); ++i)
      mv2 += mass[i] * state.velocity.col(i).matrix().squaredNorm();
    samples_.push_back(0.5 * mv2 / state.size());
  }
  if (++in_block_ < p_.block) return false;
  // A block is complete.
  blocks_.push_back(mean_error(samples_).mean);
  samples_.clear();
  in_block_ = 0;
  const MeanError m = mean_error(blocks_);
  const double se = blocks_.size() > 1 ? m.error : INFINITY;
  fail_if_too_long(m.mean, se);
  if (blocks_.size() < 5) return false;
  if (se <= p_.tolerance * p_.temperature / 3 ||
      std::abs(m.mean - p_.temperature) > 3 * se + p_.tolerance * p_.temperature)
    end_round(log);
  return done_;
}

void Calibration::end_round(const std::function<void(const std::string&)>& log) {
  const MeanError m = mean_error(blocks_);
  const double target = p_.temperature, tol = p_.tolerance;
  const bool ok = std::abs(m.mean / target - 1) <= tol && m.error <= tol * target / 3;
  within_ = ok && warmed_ ? within_ + 1 : 0;
  if (log)
    log(fmt("  calibration round %.0f: Gamma %.6g -> T %.5g +- %.2g", r_.rounds, Gamma_, m.mean,
            m.error) +
        fmt(" over %.0f blocks", double(blocks_.size())) +
        (within_ == 1 ? " (within tolerance)" : "") +
        (within_ == 2 ? " (within tolerance again: frozen at this measured Gamma)" : ""));
  r_.temperature = m.mean;
  r_.temperature_error = m.error;
  if (within_ == 2) { // freeze the Gamma just measured
    done_ = true;
    r_.Gamma = Gamma_;
    r_.equilibration_steps = done_steps_;
    r_.equilibration_time = done_steps_ * dt_;
    return;
  }
  Gamma_ *= std::clamp(target / m.mean, 0.25, 4.0);
  if (!warmed_ && std::abs(m.mean / target - 1) <= 3 * tol) {
    // Close to the target: let the structure age at about the right temperature, unmeasured.
    warmed_ = true;
    phase_ = warmup;
    left_ = p_.warmup;
    if (log) log(fmt("  calibration warm-up: %.0f steps at Gamma %.6g", double(p_.warmup), Gamma_));
    if (left_ == 0) start_round();
    return;
  }
  start_round();
}

CalibrationResult Calibration::result() const {
  return r_;
}

void Calibration::save(Archive& out) const {
  out.put_reals("result", {r_.temperature_target, r_.Gamma_initial, r_.Gamma, r_.temperature,
                           r_.temperature_error, r_.equilibration_time, Gamma_});
  out.put_ints("counters", {r_.equilibration_steps, r_.rounds, phase_, left_, in_block_,
                            done_steps_, warmed_, done_, within_});
  out.put_reals("blocks", blocks_);
  out.put_reals("samples", samples_);
}

void Calibration::load(const Archive& in) {
  const auto& r = in.get_reals("result");
  const auto& c = in.get_ints("counters");
  if (r.size() != 7 || c.size() != 9) throw std::runtime_error("calibration archive: wrong sizes");
  r_.temperature_target = r[0], r_.Gamma_initial = r[1], r_.Gamma = r[2], r_.temperature = r[3];
  r_.temperature_error = r[4], r_.equilibration_time = r[5], Gamma_ = r[6];
  r_.equilibration_steps = c[0], r_.rounds = static_cast<int>(c[1]), phase_ = c[2], left_ = c[3];
  in_block_ = c[4], done_steps_ = c[5], warmed_ = c[6] != 0, done_ = c[7] != 0, within_ = c[8];
  blocks_ = in.get_reals("blocks");
  samples_ = in.get_reals("samples");
}

} // namespace granudiff
