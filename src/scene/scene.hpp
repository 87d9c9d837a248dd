#pragma once
// A scene: every parameter of one run, read from TOML, validated once, then immutable. Every
// section's parameters and reader live in src/scene/ (README "How the code is organised"):
// scene.cpp ([system], [contact], [agitation], [initial], [neighbours], [run]),
// stepper_params ([integrator]), prepare_params ([prepare], [jam]), calibration_params (the
// calibration keys of [agitation]), observer_params (run.observers; the observers' own sections,
// [displacement], [pdf], ..., are read by the readers their files register); each key is
// declared once (src/scene/reader.hpp: Key) with its default and meaning.
// key_catalogue lists them (`granudiff keys`) and refuses unknown ones; scene_edits applies
// --set and --unset; README "Scene keys" explains the keys. Errors throw InputError naming the
// key, the value and what is allowed. Only the run layer (src/run/run_scene.hpp) and the
// command line read a Scene: every other part gets its own parameters, built from it there
// (model_params(), observer_params(), and the run layer's simulation_params and packing_params).
#include <Eigen/Core>
#include <any>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <toml++/toml.h>

#include "src/scene/calibration_params.hpp"
#include "src/scene/model_params.hpp"
#include "src/scene/observer_params.hpp"
#include "src/scene/prepare_params.hpp"
#include "src/scene/scene_edits.hpp"
#include "src/scene/stepper_params.hpp"

namespace granudiff {

// What a scene is read for: the command decides which keys are required.
enum class ScenePurpose { run, prepare, jam };

struct Scene {
  // [system]
  int n = 0;
  double r_small = 0.5, r_large = 0.7, mass = 1.0;
  double lx = 0, ly = 0; // 0 with initial.from until the packing is read (build_simulation)
  bool periodic = true;
  std::optional<double> phi; // system.phi: target area fraction of prepare (and of a packing)
  // [contact]
  std::string normal = "hertz"; // contact.normal
  double kn = 2e5, kt = 2e5, mu = 0.1, gamma_n = 5.0;
  // [agitation]: absent means no damping and no kicks
  std::optional<AgitationParams> agitation;
  // [initial]
  std::string from;         // initial.from: a packing file (granudiff prepare); "" if none
  std::string placement;    // "" (explicit initial.position or initial.from) or "random"
  Eigen::Array2Xd position; // explicit positions (empty with placement = "random")
  // Empty when all zero (the default): a scene's start is copied (SimulationParams), so it holds
  // no N-sized arrays of zeros; build_simulation makes the zeros in the State.
  Eigen::Array2Xd velocity;
  Eigen::ArrayXd omega;
  // [integrator], [neighbours]
  StepperOptions integrator;
  double skin = 0.3;
  // [run]
  std::int64_t steps = 0;
  std::uint64_t seed = 0;
  bool has_seed = false;
  std::int64_t trajectory_every = 0;
  std::int64_t check_every = 100;
  std::int64_t checkpoint_every = 0, equilibrate = 0; // run.checkpoint_every, run.equilibrate
  // run.observers (run only) and the observers' sections, by name (src/scene/observer_params.hpp)
  std::vector<std::string> observers;
  std::map<std::string, std::any> observer_sections;
  // [prepare], [jam]
  PrepareParams prepare;
  JamParams jam;

  // Every key with its resolved value (defaults filled in), for provenance in output files.
  toml::table resolved;

  bool frictional() const { return mu > 0 && kt > 0; }
  // The model's parameters (make_model) and the observers' (make_observers).
  ModelParams model_params() const {
    return {n, r_small, r_large, mass, kn, kt, mu, gamma_n, agitation, skin, seed, normal};
  }
  // The observers' parameters (two-disk scenes record their contact events).
  ObserverParams observer_params() const {
    return {observers, check_every, trajectory_every, n == 2, observer_sections};
  }
  // Total area of the disks (N/2 small, N - N/2 large).
  double disk_area() const;
};

// Parses TOML text (origin names it in messages), applies the edits, and validates for
// `purpose`. run needs run.steps and a box: system.box, initial.from (the packing's), or
// system.phi (the run layer prepares the packing as prepare does, so the scene resolves the same
// initial box and [prepare] keys). prepare needs system.phi. Where the disks are compressed
// (prepare, jam, a run at system.phi without initial.from) they are placed at random unless
// initial.position is given, in system.box or, by default, the seed-shaped box of area fraction
// prepare.phi_initial.
Scene parse_scene(std::string_view toml_text, const SceneEdits& edits,
                  const std::string& origin = "scene", ScenePurpose purpose = ScenePurpose::run);
Scene load_scene(const std::string& path, const SceneEdits& edits,
                 ScenePurpose purpose = ScenePurpose::run);

// The seed's box shape Lx : Ly = 57 : 102 (small diameters), scaled so that disks of total area
// `disk_area` cover the fraction `phi`.
std::pair<double, double> seed_box(double disk_area, double phi);

} // namespace granudiff
