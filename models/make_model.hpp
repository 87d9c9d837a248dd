#pragma once
// Builds the model a scene asks for: the one DiskModel instantiation that carries exactly the
// scene's features.
#include "models/model.hpp"
#include "src/scene/scene.hpp"

#include <memory>

namespace granudiff {

std::unique_ptr<Model> make_model(const Scene& scene);

} // namespace granudiff
