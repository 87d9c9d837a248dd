#include "integrators/gjf.hpp"
#include "integrators/cached_forces.hpp"
#include "integrators/half_kick.hpp"

#include <cmath>

namespace granudiff {

void GronbechJensenFarago::step(State& state, Model& model) {
  const Particles& p = model.particles();
  const auto& agitation = model.agitation();
  const double h = dt_;
  const int n = state.size();
  if (primed_step_ != state.step || forces_.force.cols() != n) {
    model.refresh_pairs(state);
    model.evaluate(state, 0.0, forces_);
    ++evaluations_;
  }

  half_kick(state, p, forces_, h); // velocity: v + (h/(2m)) F, spins: w^{n+1/2}
  double a = 1, b = 1;
  if (agitation) {
    const double g = 0.5 * agitation->gamma * h;
    a = (1 - g) / (1 + g);
    b = 1 / (1 + g);
    half_ = state.velocity;
    set_impulses(*agitation, p, state.step, h, impulse_);
    // The drift velocity vbar = b (v + (h/(2m)) F + beta / (2m)).
    state.velocity = b * (half_ + (impulse_.rowwise() * p.inv_mass.transpose()) * 0.5);
  }
  state.position += h * state.velocity;
  model.refresh_pairs(state);
  model.evaluate(state, h, forces_); // at (x^{n+1}, vbar, w^{n+1/2}), history advanced by h v_t
  ++evaluations_;
  commit_history(state, forces_);
  if (agitation) // v^{n+1} = a (v + (h/(2m)) F^n) + (h/(2m)) F^{n+1} + (b/m) beta
    state.velocity = a * half_ + (impulse_.rowwise() * p.inv_mass.transpose()) * b;
  half_kick(state, p, forces_, h);
  state.time += h;
  ++state.step;
  primed_step_ = state.step;
}

void GronbechJensenFarago::save(Archive& out) const {
  save_cache(out, "gjf.", forces_, primed_step_, evaluations_);
}

void GronbechJensenFarago::load(const Archive& in) {
  load_cache(in, "gjf.", forces_, primed_step_, evaluations_);
}

const Forces& GronbechJensenFarago::end_forces(const State& state, const Model& model) {
  return cached_end_forces(primed_step_ == state.step, forces_, fresh_, state, model);
}

} // namespace granudiff
