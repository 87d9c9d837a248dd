#pragma once
// BAOAB (Leimkuhler-Matthews) adapted to agitated frictional disks (stepper "baoab").
//
// Splitting of the generator into B (kicks by contact forces and torques), A (drift of the
// configurational variables: positions and tangential histories) and O (the exact
// Ornstein-Uhlenbeck flow of the background damping plus kicks). One step n -> n+1 of size h,
// F^n, tau^n the forces of the previous step's last B (cached):
//   B  v_B = v^n + (h/2) F^n / m,          w^{n+1/2} = w^n + (h/2) tau^n / I
//   A  x  += (h/2) v_B
//   O  v_O = exp(-gamma h) v_B + c sqrt(Gamma h) R^n / m
//   A  x  += (h/2) v_O                     (so x^{n+1} = x^n + h vbar, vbar = (v_B + v_O)/2)
//      s^{n+1} = Proj_cap[ s^n + h v_t(x^{n+1}, vbar, w^{n+1/2}) ],
//      F^{n+1}, tau^{n+1} at (x^{n+1}, vbar, w^{n+1/2}, s^{n+1})       (one evaluation)
//   B  v^{n+1} = v_O + (h/2) F^{n+1} / m,  w^{n+1} = w^{n+1/2} + (h/2) tau^{n+1} / I
// O is the exact OU transition over h. In our noise convention (continuum <f(t) . f(t')> =
// Gamma delta(t - t'), i.e. Gamma/2 per component; models/agitation.hpp) the OU process
// m dv = -m gamma v dt + f dt has the transition v(h) = exp(-gamma h) v(0) + eta with
// <eta . eta> = (Gamma / m^2) int_0^h exp(-2 gamma u) du = (Gamma / (2 gamma m^2))(1 - exp(-2 gamma
// h)). The kick sqrt(Gamma h) c R / m has <.> = Gamma h c^2 / m^2 (as <R . R> = 1), so
//   c^2 = (1 - exp(-2 gamma h)) / (2 gamma h)    (c -> 1 as gamma h -> 0).
// A free disk then samples the stationary <v^2> = Gamma / (2 gamma m^2) exactly at every h.
// The uniform-noise option keeps the same variance; only Gaussian kicks make O exact in law.
// Spins get B and A updates only (no agitation on spins).
// The history is a configurational variable: it advances at the drift, with the slip velocity
// of the drift velocities, exactly as the positions do (x^{n+1} - x^n = h vbar). Advancing it
// with v_O alone would put the whole step's kick into s (h dW instead of the (h/2) dW that
// matches x), and a sticking contact's history would drift away from the relative
// displacement of the contact points.
// Without [agitation]: O is the identity, the two A's merge, and the scheme is velocity Verlet,
// the same trajectory as stepper "verlet" bit for bit.
//
// Orders for this SDE (additive noise, Gaussian kicks): strong order 1. Weak order 2 for
// conservative position-dependent forces; configurational superconvergence for the harmonic
// trap: the stationary <x^2> is exact at every h, and <v^2> = (kT/m)(1 - (omega h)^2 / 4)
// (error O(h^2)); a free disk has the exact stationary velocity law and autocorrelation, but
// the diffusion coefficient D (gamma h / 2) coth(gamma h / 2) = D (1 + (gamma h)^2 / 12 + ...).
// Velocity-dependent contact forces (normal damping, slip rate) break the B/A/O separation:
// they are evaluated at the velocities available at the B step, here the drift velocity vbar
// (the analogue of Verlet's half-step velocity), which lags the B step by h/2: for those
// terms the order drops to 1 (as for stepper "verlet"; deterministic, on a sticking oblique
// impact, the measured order falls from 1.9 towards 1 as h decreases). Contact onset with
// normal damping is a force jump (0 to gamma_n |v_n|): first order per collision for every
// fixed-step scheme. Uniform kicks: weak order 1 for generic observables (second moments of
// linear problems keep the Gaussian values).
// Cost: one force evaluation per step (plus one on the first step).
// end_forces(): the step's own evaluation F^{n+1}, tau^{n+1} at x^{n+1} and s^{n+1}, made with the
// drift velocity vbar = (v_B + v_O)/2 and the spins w^{n+1/2} (without agitation: Verlet's
// half-step velocities), so its normal damping and virial are those of vbar, not of the returned
// v^{n+1}. save(): that evaluation (the next step's first B reads it), its step, the count.
#include "integrators/stepper.hpp"

#include <cstdint>

namespace granudiff {

class Baoab final : public Stepper {
public:
  explicit Baoab(double dt) : dt_(dt) {}
  void step(State& state, Model& model) override;
  std::string name() const override { return "baoab"; }
  long force_evaluations() const override { return evaluations_; }
  void save(Archive& out) const override;
  void load(const Archive& in) override;
  const Forces& end_forces(const State& state, const Model& model) override;

private:
  double dt_;
  Forces forces_;                  // the last B's forces, reused by the next step's first B
  Eigen::Array2Xd drift_velocity_; // vbar, swapped into the state for the evaluation
  std::int64_t primed_step_ = -1;
  long evaluations_ = 0;
  Forces fresh_; // end_forces() before the first step
};

} // namespace granudiff
