#include "src/protocols/fire.hpp"

#include "src/core/errors.hpp"

#include <algorithm>
#include <cmath>

namespace granudiff {

double force_residual(const Forces& f, const Model& model) {
  const auto& radius = model.particles().radius;
  double r2 = f.force.size() ? f.force.colwise().squaredNorm().maxCoeff() : 0.0;
  double t = f.torque.size() ? (f.torque.abs() / radius).maxCoeff() : 0.0;
  return std::max(std::sqrt(r2), t);
}

FireResult fire_relax(State& state, Model& model, const FireOptions& o) {
  const Particles& p = model.particles();
  const double dt_max = o.dt_max_factor * o.dt_start;
  Forces f;
  FireResult result;
  state.velocity.setZero();
  state.omega.setZero();
  model.refresh_pairs(state);
  model.evaluate(state, 0.0, f);
  if (model.has_history()) commit_history(state, f);

  double dt = o.dt_start, alpha = o.alpha_start;
  int positive = 0;
  while (true) {
    result.residual = force_residual(f, model);
    if (result.residual < o.force_tolerance) {
      // Confirm at rest: the damping part of the forces vanishes with the velocities.
      state.velocity.setZero();
      state.omega.setZero();
      model.evaluate(state, 0.0, f);
      if (model.has_history()) commit_history(state, f);
      result.residual = force_residual(f, model);
      if (result.residual < o.force_tolerance) {
        result.converged = true;
        return result;
      }
      alpha = o.alpha_start;
      positive = 0;
    }
    if (result.steps >= o.max_steps) break;

    const double power = (f.force * state.velocity).sum() + (f.torque * state.omega).sum();
    // P = 0 (at rest, e.g. after the at-rest check) counts as uphill-free: halving dt there would
    // shrink it at every restart.
    if (power >= 0) {
      const double u2 = (state.velocity.colwise().squaredNorm() * p.mass.transpose()).sum() +
                        (state.omega.square() / p.inv_inertia).sum();
      const double g2 = (f.force.colwise().squaredNorm() * p.inv_mass.transpose()).sum() +
                        (f.torque.square() * p.inv_inertia).sum();
      if (g2 > 0) {
        // u <- (1 - alpha) u + alpha |u| g / |g|, in terms of v and w.
        const double c = alpha * std::sqrt(u2 / g2);
        state.velocity =
            (1 - alpha) * state.velocity + c * (f.force.rowwise() * p.inv_mass.transpose());
        state.omega = (1 - alpha) * state.omega + c * f.torque * p.inv_inertia;
      }
      if (++positive > o.n_min) {
        dt = std::min(dt * o.f_inc, dt_max);
        alpha *= o.f_alpha;
      }
    } else {
      dt *= o.f_dec;
      alpha = o.alpha_start;
      positive = 0;
      state.velocity.setZero();
      state.omega.setZero();
    }

    state.velocity += dt * (f.force.rowwise() * p.inv_mass.transpose());
    state.omega += dt * f.torque * p.inv_inertia;
    state.position += dt * state.velocity;
    model.refresh_pairs(state);
    model.evaluate(state, dt, f);
    if (model.has_history()) commit_history(state, f);
    ++result.steps;
    if (!state.position.allFinite())
      throw UnstableRun("unstable relaxation: non-finite positions after " +
                        std::to_string(result.steps) + " FIRE steps; reduce prepare.fire_dt (now " +
                        std::to_string(o.dt_start) + ")");
  }
  state.velocity.setZero();
  state.omega.setZero();
  return result;
}

} // namespace granudiff
