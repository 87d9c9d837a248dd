#pragma once
// The observers of a run's production stage, built from their parameters.
#include "src/observables/observer.hpp"
#include "src/scene/observer_params.hpp"

#include <memory>
#include <string>
#include <vector>

namespace granudiff {

// The observers of run.observers (params.observers) and those their own keys ask for (the
// trajectory, the two-disk contact record), in the registry's order; a listed observer whose own
// interval key is 0 is left out.
std::vector<std::unique_ptr<Observer>> make_observers(const ObserverParams& params);

// The names of the registry's rows that run.observers chooses, in its order: what run.observers
// accepts (the registry registers them, src/scene/observer_params.hpp: ListableObservers).
std::vector<std::string> listable_observers();

} // namespace granudiff
