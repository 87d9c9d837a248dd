#pragma once
// The observers of a run's production stage, built from the scene.
#include "src/observables/observer.hpp"
#include "src/scene/scene.hpp"

#include <memory>
#include <vector>

namespace granudiff {

std::vector<std::unique_ptr<Observer>> make_observers(const Scene& scene);

} // namespace granudiff
