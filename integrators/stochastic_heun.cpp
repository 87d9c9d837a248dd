#include "integrators/stochastic_heun.hpp"
#include "src/core/pair_index.hpp"
#include "src/core/threads.hpp"

#include <utility>

namespace granudiff {

namespace {

// F/m - gamma v, one component of the drift of v: one expression for both stages, so that the
// corrector recomputes a(y^n) with the predictor's bits instead of storing it.
inline double drift(double force, double inv_mass, double gamma, double v) {
  return force * inv_mass - gamma * v;
}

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
  if (agitation) set_kicks(*agitation, p, state.step, h, 1.0, kick_, &start.ranges);
  predictor_.position.resize(2, n);
  predictor_.velocity.resize(2, n);
  predictor_.omega.resize(n);
  const double* inv_mass = p.inv_mass.data();
  const double* inv_inertia = p.inv_inertia.data();
  const double* kick = agitation ? kick_.data() : nullptr;

  // Predictor, on a copy that shares the step's pair list. Every loop below updates each disk
  // on its own, threaded on the pair loop's owners of the disks (src/core/pair_index.hpp): the
  // same bits on any thread count. Restrict pointers and the kick's branch outside the loop let
  // the compiler vectorise them (studies/bench/PROFILE.md, "Round seven").
  predictor_.time = state.time + h;
  predictor_.step = state.step + 1;
  {
    const double* __restrict x = state.position.data();
    const double* __restrict v = state.velocity.data();
    const double* __restrict w = state.omega.data();
    const double* __restrict force = start.force.data();
    const double* __restrict torque = start.torque.data();
    double* __restrict px = predictor_.position.data();
    double* __restrict pv = predictor_.velocity.data();
    double* __restrict pw = predictor_.omega.data();
    for_owned_disks(start.ranges, n, [=](int first, int last) {
      for (int i = first; i < last; ++i) {
        px[2 * i] = x[2 * i] + h * v[2 * i];
        px[2 * i + 1] = x[2 * i + 1] + h * v[2 * i + 1];
        pv[2 * i] = v[2 * i] + h * drift(force[2 * i], inv_mass[i], gamma, v[2 * i]);
        pv[2 * i + 1] =
            v[2 * i + 1] + h * drift(force[2 * i + 1], inv_mass[i], gamma, v[2 * i + 1]);
      }
      if (kick)
        for (int c = 2 * first; c < 2 * last; ++c)
          pv[c] += kick[c];
      for (int i = first; i < last; ++i)
        pw[i] = w[i] + h * torque[i] * inv_inertia[i];
    });
  }
  // Evaluated in the state itself, its arrays swapped with the predictor's (O(1)), so that the
  // evaluation reads the step's pair list and index, not a copy of them (half the list's
  // memory traffic and cache footprint at large N). Its histories s~ = s + h v_t(y^n) are
  // formed in the evaluation (history_step, models/model.hpp), which projects them on the
  // predicted cap: no pass writes them.
  const auto swap_in_predictor = [&] {
    state.position.swap(predictor_.position);
    state.velocity.swap(predictor_.velocity);
    state.omega.swap(predictor_.omega);
    std::swap(state.time, predictor_.time);
    std::swap(state.step, predictor_.step);
  };
  swap_in_predictor();
  predicted_.history_step = {start.slip_rate.data(), nullptr, h};
  evaluate(model, state, 0.0, predicted_);
  predicted_.history_step = {};
  swap_in_predictor(); // back: the state holds y^n again

  // Corrector: from the step's start, averaging the two drifts, with the same kick; counts the
  // disks beyond the list's skin check (models/model.hpp, contract) at the corrected positions.
  const double half = 0.5 * h;
  const SkinCheck skin = model.skin_check(state);
  long beyond = 0;
  {
    double* __restrict x = state.position.data();
    double* __restrict v = state.velocity.data();
    double* __restrict w = state.omega.data();
    const double* __restrict pv = predictor_.velocity.data();
    const double* __restrict force = start.force.data();
    const double* __restrict pforce = predicted_.force.data();
    const double* __restrict torque = start.torque.data();
    const double* __restrict ptorque = predicted_.torque.data();
    for_owned_disks(start.ranges, n, [=, &beyond](int first, int last) {
      for (int i = first; i < last; ++i) {
        x[2 * i] += half * (v[2 * i] + pv[2 * i]);
        x[2 * i + 1] += half * (v[2 * i + 1] + pv[2 * i + 1]);
        v[2 * i] += half * (drift(force[2 * i], inv_mass[i], gamma, v[2 * i]) +
                            pforce[2 * i] * inv_mass[i] - gamma * pv[2 * i]);
        v[2 * i + 1] += half * (drift(force[2 * i + 1], inv_mass[i], gamma, v[2 * i + 1]) +
                                pforce[2 * i + 1] * inv_mass[i] - gamma * pv[2 * i + 1]);
      }
      if (kick)
        for (int c = 2 * first; c < 2 * last; ++c)
          v[c] += kick[c];
      for (int i = first; i < last; ++i)
        w[i] += half * (torque[i] + ptorque[i]) * inv_inertia[i];
      if (skin.reference) {
        const long count = skin.count_beyond(x, first, last);
#pragma omp atomic
        beyond += count;
      }
    });
  }
  state.time += h;
  ++state.step;

  // Step boundary: refresh the list, evaluate at y^{n+1}, project s' (commit) and keep the
  // forces as the next step's stage 1. The corrected histories s^n + (h/2) (v_t(y^n) + v_t(y~))
  // are formed in that evaluation when the refresh keeps the pairs; before a rebuild, which
  // carries them over to the new list, they are written into the state.
  const bool keeps_pairs = skin.reference && beyond == 0;
  if (!keeps_pairs) {
    const std::int64_t np = static_cast<std::int64_t>(state.history.size());
    double* __restrict s = state.history.data();
    const double* __restrict rate = start.slip_rate.data();
    const double* __restrict prate = predicted_.slip_rate.data();
    parallel_for(np, [=](std::int64_t k) { s[k] += half * (rate[k] + prate[k]); });
  }
  model.refresh_pairs_counted(state, beyond);
  if (keeps_pairs) {
    start_rate_.swap(start.slip_rate); // read by the evaluation that writes start's new ones
    start.history_step = {start_rate_.data(), predicted_.slip_rate.data(), half};
  }
  evaluate(model, state, 0.0, start);
  start.history_step = {};
  commit_history(state, start);
}

} // namespace granudiff
