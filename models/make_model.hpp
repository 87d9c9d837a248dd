#pragma once
// Builds the model a scene asks for: the one DiskModel instantiation that carries exactly the
// scene's features.
#include "models/model.hpp"
#include "src/scene/model_params.hpp"

#include <memory>

namespace granudiff {

// The model of `params` in `box` (the scene's own box, a packing's, or one a protocol changes);
// with agitated = false, without background damping and kicks (relaxation is mechanical only).
std::unique_ptr<Model> make_model(const ModelParams& params, const Box& box, bool agitated = true);

} // namespace granudiff
