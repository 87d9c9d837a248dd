#pragma once
// Gronbech-Jensen-Farago (G-JF) Langevin integrator (stepper "gjf").
//
// One step n -> n+1 of size h (F^n: forces of the previous step's evaluation, cached), with
// a = (1 - gamma h/2) / (1 + gamma h/2), b = 1 / (1 + gamma h/2):
//   x^{n+1} = x^n + b h v^n + (b h^2 / (2m)) F^n + (b h / (2m)) beta^n
//   v^{n+1} = a v^n + (h / (2m)) (a F^n + F^{n+1}) + (b / m) beta^n
//   beta^n  = sqrt(Gamma h) R^n: the kick impulse over the step (models/agitation.hpp), the SAME
//             in both lines.
// Noise convention: the continuum force has <f(t) . f(t')> = Gamma delta(t - t'), i.e. Gamma/2
// per component, so each component of beta has variance Gamma h / 2, which is G-JF's
// <beta^2> = 2 m gamma kT h with kT = Gamma / (4 m gamma) (the T of models/agitation.hpp).
// With this variance G-JF has, at every stable h: the exact free-particle diffusion
// coefficient D = kT / (m gamma) (the impulse beta^k moves x by beta^k / (m gamma) in total),
// the exact stationary free-particle <v^2> = 2 kT / m, and the exact stationary <x^2> in a
// harmonic trap; its <v^2> in a trap is (2 kT/m)(1 - (omega h)^2 / 4).
// Spins: plain Verlet half kicks, w^{n+1/2} = w^n + (h/2) tau^n / I, w^{n+1} = w^{n+1/2} +
// (h/2) tau^{n+1} / I. The history advances with the drift, at the drift velocity
// vbar = (x^{n+1} - x^n) / h = b (v^n + (h/(2m)) F^n + beta^n / (2m)):
//   s^{n+1} = Proj_cap[ s^n + h v_t(x^{n+1}, vbar, w^{n+1/2}) ],
// and F^{n+1}, tau^{n+1} are evaluated at (x^{n+1}, vbar, w^{n+1/2}, s^{n+1}).
// Without [agitation]: gamma = 0, beta = 0, a = b = 1, vbar = Verlet's half-step velocity, and
// the scheme is velocity Verlet, the same trajectory as stepper "verlet" bit for bit.
//
// Orders for this SDE (additive noise, Gaussian kicks): strong order 1; weak order 2 for
// position-dependent forces, with the exact configurational and diffusive properties above.
// Velocity-dependent contact forces (normal damping, slip rate) are evaluated at vbar, which
// lags the evaluation instant by h/2: first order for those terms (as for "verlet" and "baoab");
// contact onset with normal damping is a force jump, first order per collision for every
// fixed-step scheme.
// Uniform kicks keep the variance, so the second-moment properties above are unchanged; generic
// observables fall to weak order 1.
// Cost: one force evaluation per step (plus one on the first step).
// end_forces(): the step's own evaluation F^{n+1}, tau^{n+1} at x^{n+1} and s^{n+1}, made with the
// drift velocity vbar and the spins w^{n+1/2} (without agitation: Verlet's half-step
// velocities), so its normal damping and virial are those of vbar, not of the returned v^{n+1}.
// save(): that evaluation (the next step reads F^n, tau^n from it), its step, the count.
#include "integrators/stepper.hpp"

#include <cstdint>

namespace granudiff {

class GronbechJensenFarago final : public Stepper {
public:
  explicit GronbechJensenFarago(double dt) : dt_(dt) {}
  void step(State& state, Model& model) override;
  std::string name() const override { return "gjf"; }
  long force_evaluations() const override { return evaluations_; }
  void save(Archive& out) const override;
  void load(const Archive& in) override;
  const Forces& end_forces(const State& state, const Model& model) override;

private:
  double dt_;
  Forces forces_;           // F^n, tau^n
  Eigen::Array2Xd half_;    // v^n + (h/(2m)) F^n
  Eigen::Array2Xd impulse_; // beta^n
  std::int64_t primed_step_ = -1;
  long evaluations_ = 0;
  Forces fresh_; // end_forces() before the first step
};

} // namespace granudiff
