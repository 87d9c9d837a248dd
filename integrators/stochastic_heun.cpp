#include "integrators/stochastic_heun.hpp"
#include "src/core/threads.hpp"

namespace granudiff {

namespace {

// Its registry row (integrators/stepper.hpp: StepperRow): traits (stepper_traits.hpp; the reasons
// in README "Steppers") and factory. On the elastic restitution its leading terms partly cancel and
// the local slopes rise from 3.1 to 4.4 over t_c/32 .. t_c/512: only its order 2 is asserted, as a
// lower bound.
const StepperRow kRow{StepperKind::heun,
                      {.stability_limit = 0.123,
                       .order = 2,
                       .symplectic = false,
                       .collision = {2.0, 1.0, 2.0, true},
                       .tangential = {1.7, true},
                       .weak = {2, 2, 0, 2, 2}},
                      make_fixed_step<StochasticHeun>};

} // namespace

void StochasticHeun::advance(State& state, Model& model) {
  const Particles& p = model.particles();
  const auto& agitation = model.agitation();
  const double h = dt();
  const int n = state.size();
  Forces& start = carried(); // stage 1: forces, torques, slip rates at y^n

  const double gamma = agitation ? agitation->gamma : 0.0;
  if (agitation) set_kicks(*agitation, p, state.step, h, 1.0, kick_);
  drift_.resize(2, n);
  predictor_.position.resize(2, n);
  predictor_.velocity.resize(2, n);
  predictor_.omega.resize(n);
  const double* inv_mass = p.inv_mass.data();
  const double* inv_inertia = p.inv_inertia.data();
  const double* kick = agitation ? kick_.data() : nullptr;

  // Predictor, on a copy that shares the step's pair list. Every loop below updates each disk
  // (or pair) on its own: threaded, the same bits on any thread count.
  predictor_.time = state.time + h;
  predictor_.step = state.step + 1;
  {
    const double* x = state.position.data();
    const double* v = state.velocity.data();
    const double* w = state.omega.data();
    const double* force = start.force.data();
    const double* torque = start.torque.data();
    double* drift = drift_.data();
    double* px = predictor_.position.data();
    double* pv = predictor_.velocity.data();
    double* pw = predictor_.omega.data();
    parallel_for(n, [=](int i) {
      for (int c = 2 * i; c < 2 * i + 2; ++c) {
        drift[c] = force[c] * inv_mass[i] - gamma * v[c];
        px[c] = x[c] + h * v[c];
        pv[c] = v[c] + h * drift[c];
        if (kick) pv[c] += kick[c];
      }
      pw[i] = w[i] + h * torque[i] * inv_inertia[i];
    });
  }
  // A new list (once per rebuild): copy it with its index. Equal ids mean equal pairs.
  if (predictor_.pairs.id() != state.pairs.id() ||
      predictor_.pair_index.pairs_id != state.pair_index.pairs_id) {
    predictor_.pairs = state.pairs;
    predictor_.pair_index = state.pair_index;
  }
  const std::int64_t np = static_cast<std::int64_t>(state.history.size());
  predictor_.history.resize(np);
  parallel_for(np, [&](std::int64_t k) {
    predictor_.history[k] = state.history[k] + h * start.slip_rate[k];
  });
  evaluate(model, predictor_, 0.0, predicted_); // projects s~ on the predicted cap

  // Corrector: from the step's start, averaging the two drifts, with the same kick.
  const double half = 0.5 * h;
  {
    double* x = state.position.data();
    double* v = state.velocity.data();
    double* w = state.omega.data();
    const double* drift = drift_.data();
    const double* pv = predictor_.velocity.data();
    const double* force = predicted_.force.data();
    const double* torque = start.torque.data();
    const double* ptorque = predicted_.torque.data();
    parallel_for(n, [=](int i) {
      for (int c = 2 * i; c < 2 * i + 2; ++c) {
        x[c] += half * (v[c] + pv[c]);
        v[c] += half * (drift[c] + force[c] * inv_mass[i] - gamma * pv[c]);
        if (kick) v[c] += kick[c];
      }
      w[i] += half * (torque[i] + ptorque[i]) * inv_inertia[i];
    });
  }
  parallel_for(np, [&](std::int64_t k) {
    state.history[k] += half * (start.slip_rate[k] + predicted_.slip_rate[k]);
  });
  state.time += h;
  ++state.step;

  // Step boundary: refresh the list, project s' (commit) and keep the forces as the next
  // step's stage 1.
  model.refresh_pairs(state);
  evaluate(model, state, 0.0, start);
  commit_history(state, start);
}

} // namespace granudiff
