#pragma once
// The observers of a run's production stage, built from their parameters.
#include "src/observables/observer.hpp"
#include "src/scene/observer_params.hpp"

#include <memory>
#include <vector>

namespace granudiff {

std::vector<std::unique_ptr<Observer>> make_observers(const ObserverParams& params);

} // namespace granudiff
