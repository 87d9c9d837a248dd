#pragma once
// Background damping and random kicks on the translational velocities (never on spins).
//
// Noise convention (README "Agitation"): over a step dt every disk receives the impulse
// sqrt(Gamma dt) R, with R = (R_x, R_y) bounded, zero mean and <R . R> = 1: each component
// uniform on [-sqrt(3/2), sqrt(3/2)] (variance 1/2). This is the seed's discretisation
// f = sqrt(Gamma/dt) R, taken as the definition; it corresponds to the continuum
// <f_i(t) . f_j(t')> = Gamma delta(t - t') delta_ij (the seed's printed 2 Gamma is a slip).
// The damping -m gamma v is integrated exactly over the step (factor exp(-gamma dt)), so a free
// disk has the stationary <v^2> = Gamma dt / (m^2 (1 - exp(-2 gamma dt))), which tends to
// Gamma / (2 gamma m^2) as dt -> 0, i.e. T = m <v^2> / 2 = Gamma / (4 m gamma).
#include "src/particles.hpp"
#include "src/rng.hpp"

#include <Eigen/Core>
#include <cmath>
#include <cstdint>

namespace granudiff {

struct Agitation {
  double gamma;
  double Gamma;
  std::uint64_t seed;

  // Stationary <v^2> of a free disk under this scheme (the reference of the free-disk test).
  double free_v2(double m, double dt) const {
    return Gamma * dt / (m * m * (-std::expm1(-2 * gamma * dt)));
  }
};

// v <- exp(-gamma dt) v + sqrt(Gamma dt) R / m, with R keyed by (seed, kicks, step, disk).
inline void apply_agitation(const Agitation& a, const Particles& p, std::int64_t step, double dt,
                            Eigen::Array2Xd& velocity) {
  const CounterRng rng(a.seed, Stream::kicks);
  const double decay = std::exp(-a.gamma * dt);
  const double amplitude = std::sqrt(a.Gamma * dt) * std::sqrt(1.5); // uniform(-1,1) * sqrt(3/2)
  for (int i = 0; i < velocity.cols(); ++i) {
    const auto u = rng.uniform2(static_cast<std::uint64_t>(step), static_cast<std::uint32_t>(i));
    const double scale = amplitude * p.inv_mass[i];
    velocity(0, i) = decay * velocity(0, i) + scale * (2 * u[0] - 1);
    velocity(1, i) = decay * velocity(1, i) + scale * (2 * u[1] - 1);
  }
}

} // namespace granudiff
