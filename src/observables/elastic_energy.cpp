#include "src/observables/elastic_energy.hpp"

#include "models/contact_geometry.hpp"

#include <cmath>

namespace granudiff {

double elastic_energy(const State& state, const Model& model, double kn, double kt) {
  const auto& x = state.position;
  const auto& r = model.particles().radius;
  const Box& box = model.box();
  const bool history = model.has_history() && state.history.size() == state.pairs.size();
  double energy = 0;
  for (std::size_t k = 0; k < state.pairs.size(); ++k) {
    const Pair& p = state.pairs[k];
    const double delta = r[p.i] + r[p.j] - std::sqrt(separation(box, x, p.i, p.j).r2());
    if (delta <= 0) continue;
    energy += 0.4 * kn * delta * delta * std::sqrt(delta);
    if (history) energy += 0.5 * kt * std::sqrt(delta) * state.history[k] * state.history[k];
  }
  return energy;
}

} // namespace granudiff
