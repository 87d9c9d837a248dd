#pragma once
// Relaxation to mechanical equilibrium by FIRE, the fast inertial relaxation engine of
// Bitzek, Koskinen, Gaehler, Moseler, Gumbsch, Phys. Rev. Lett. 97, 170201 (2006), on
// translations AND spins, with the model's own forces (Hertz, normal damping, Mindlin with its
// history and the Coulomb cap). No agitation.
//
// Generalised coordinates are mass-weighted, u = (sqrt(m) v, sqrt(I) w) and g = (F / sqrt(m),
// tau / sqrt(I)), so that the power is P = g . u = sum F . v + tau w. One iteration, with the
// forces F (and torques tau) at the current positions, velocities and histories:
//   1. P = sum_i (F_i . v_i + tau_i w_i).
//   2. P >= 0: mix  u <- (1 - alpha) u + alpha |u| g / |g|; after more than N_min steps with
//      P >= 0, dt <- min(f_inc dt, dt_max) and alpha <- f_alpha alpha.
//      P < 0: dt <- f_dec dt, alpha <- alpha_start, v = w = 0 (the downhill run overshot).
//      (Bitzek et al. put P = 0 in the second case; at rest, where P = 0, that would halve dt
//      at every restart from rest.)
//   3. Semi-implicit Euler: v <- v + dt F / m, w <- w + dt tau / I, x <- x + dt v.
//   4. Forces at the new state with evaluate(state, h = dt): each contact's history advances by
//      dt v_t (the slip of this step, projected on the Coulomb cap) and is committed, so the
//      frictional contacts relaxed into carry their tangential springs, as in the seed's
//      protocol.
// Parameters (Bitzek et al.'s values): N_min = 5, f_inc = 1.1, f_dec = 0.5, alpha_start = 0.1,
// f_alpha = 0.99, dt_max = 10 dt_start; dt_start is prepare.fire_dt.
//
// Converged when the residual max_i max(|F_i|, |tau_i| / R_i) (the largest net force, and the
// largest net torque as a force at the rim) is below the tolerance, at rest: when the residual
// of an iteration falls below it, velocities and spins are zeroed and the forces re-evaluated
// (h = 0, so the damping term vanishes and the histories are only projected); the relaxation
// ends if that residual is still below, and continues from rest otherwise.
#include "models/model.hpp"
#include "src/core/state.hpp"

#include <cstdint>

namespace granudiff {

struct FireOptions {
  double dt_start = 3e-4;
  double dt_max_factor = 10;
  int n_min = 5;
  double f_inc = 1.1, f_dec = 0.5, alpha_start = 0.1, f_alpha = 0.99;
  double force_tolerance = 1e-4;
  std::int64_t max_steps = 200'000;
};

struct FireResult {
  bool converged = false;
  std::int64_t steps = 0; // FIRE iterations (one force evaluation each, plus the at-rest checks)
  double residual = 0;    // max_i max(|F_i|, |tau_i| / R_i) at the end
};

// The residual of forces f: max_i max(|F_i|, |tau_i| / R_i).
double force_residual(const Forces& f, const Model& model);

// Relaxes `state` in place (positions, histories; velocities and spins end at zero).
// Throws UnstableRun on non-finite positions (a FIRE step far too large for the contacts).
FireResult fire_relax(State& state, Model& model, const FireOptions& options);

} // namespace granudiff
