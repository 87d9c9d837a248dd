#include "src/observables/elastic_energy.hpp"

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
    double dx = x(0, p.i) - x(0, p.j), dy = x(1, p.i) - x(1, p.j);
    if (box.periodic) minimum_image<true>(box, dx, dy);
    const double delta = r[p.i] + r[p.j] - std::sqrt(dx * dx + dy * dy);
    if (delta <= 0) continue;
    energy += 0.4 * kn * delta * delta * std::sqrt(delta);
    if (history) energy += 0.5 * kt * std::sqrt(delta) * state.history[k] * state.history[k];
  }
  return energy;
}

} // namespace granudiff
