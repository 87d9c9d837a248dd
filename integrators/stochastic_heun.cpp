#include "integrators/stochastic_heun.hpp"

#include <cmath>

namespace granudiff {

void StochasticHeun::step(State& state, Model& model) {
  const Particles& p = model.particles();
  const auto& agitation = model.agitation();
  const double h = dt_;
  const int n = state.size();
  if (primed_step_ != state.step || start_.force.cols() != n) {
    model.refresh_pairs(state);
    model.evaluate(state, 0.0, start_);
    ++evaluations_;
    commit_history(state, start_); // the stored history, projected at the current geometry
  }

  const double gamma = agitation ? agitation->gamma : 0.0;
  if (agitation) {
    kick_.resize(2, n);
    const double amplitude = std::sqrt(agitation->Gamma * h);
    for (int i = 0; i < n; ++i) {
      const auto r = agitation->unit_kick(state.step, i);
      kick_(0, i) = amplitude * p.inv_mass[i] * r[0];
      kick_(1, i) = amplitude * p.inv_mass[i] * r[1];
    }
  }
  drift_ = start_.force.rowwise() * p.inv_mass.transpose() - gamma * state.velocity;

  // Predictor, on a copy that shares the step's pair list.
  predictor_.time = state.time + h;
  predictor_.step = state.step + 1;
  predictor_.position = state.position + h * state.velocity;
  predictor_.velocity = state.velocity + h * drift_;
  if (agitation) predictor_.velocity += kick_;
  predictor_.omega = state.omega + h * start_.torque * p.inv_inertia;
  predictor_.pairs = state.pairs;
  predictor_.history.resize(state.history.size());
  for (std::size_t k = 0; k < state.history.size(); ++k)
    predictor_.history[k] = state.history[k] + h * start_.slip_rate[k];
  model.evaluate(predictor_, 0.0, predicted_); // projects s~ on the predicted cap
  ++evaluations_;

  // Corrector: from the step's start, averaging the two drifts, with the same kick.
  const double half = 0.5 * h;
  state.position += half * (state.velocity + predictor_.velocity);
  state.velocity += half * (drift_ + predicted_.force.rowwise() * p.inv_mass.transpose() -
                            gamma * predictor_.velocity);
  if (agitation) state.velocity += kick_;
  state.omega += half * (start_.torque + predicted_.torque) * p.inv_inertia;
  for (std::size_t k = 0; k < state.history.size(); ++k)
    state.history[k] += half * (start_.slip_rate[k] + predicted_.slip_rate[k]);
  state.time += h;
  ++state.step;

  // Step boundary: refresh the list, project s' (commit) and keep the forces as the next
  // step's stage 1.
  model.refresh_pairs(state);
  model.evaluate(state, 0.0, start_);
  ++evaluations_;
  commit_history(state, start_);
  primed_step_ = state.step;
}

} // namespace granudiff
