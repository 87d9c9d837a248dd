#pragma once
// Elastic energy of the contacts, sum over touching pairs of
//   (2/5) Kn delta^{5/2}  (Hertz)  +  (1/2) Kt delta^{1/2} s^2  (Mindlin at fixed overlap),
// with s the stored history. Pure; one pass over the pair list.
#include "models/model.hpp"
#include "src/core/state.hpp"

namespace granudiff {

double elastic_energy(const State& state, const Model& model, double kn, double kt);

} // namespace granudiff
