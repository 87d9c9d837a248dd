#include "integrators/stochastic_heun.hpp"
#include "integrators/cached_forces.hpp"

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
  if (agitation) set_kicks(*agitation, p, state.step, h, 1.0, kick_);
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

void StochasticHeun::save(Archive& out) const {
  save_cache(out, "heun.", start_, primed_step_, evaluations_);
}

void StochasticHeun::load(const Archive& in) {
  load_cache(in, "heun.", start_, primed_step_, evaluations_);
}

const Forces& StochasticHeun::end_forces(const State& state, const Model& model) {
  return cached_end_forces(primed_step_ == state.step, start_, fresh_, state, model);
}

} // namespace granudiff
