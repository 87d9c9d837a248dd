#pragma once
// What the quasistatic compression (src/protocols/compress.hpp) starts from: the disks and their
// contact law, the initial box, the start positions, the seed and the [prepare] section. The run
// layer builds it from a scene (src/run/run_scene.hpp: packing_params) for `granudiff prepare`,
// `granudiff jam` and a run at system.phi.
#include "src/scene/model_params.hpp"
#include "src/scene/prepare_params.hpp"

#include <Eigen/Core>
#include <string>

namespace granudiff {

struct PackingParams {
  ModelParams model;           // the agitation is not used (relaxation is mechanical only);
                               // model.seed (run.seed) places the disks and is recorded
  double lx = 0, ly = 0;       // the initial box (system.box or the seed-shaped one), periodic
  std::string placement;       // "random": random sequential placement; "": `position`
  Eigen::Array2Xd position;    // explicit start positions (initial.position), else empty
  PrepareParams prepare;       // the compression steps and FIRE's tolerance and limits
  std::string preparation_key; // recorded in the packing (src/io/packing_file.hpp)
};

} // namespace granudiff
