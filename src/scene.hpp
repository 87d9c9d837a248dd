#pragma once
// A scene: every parameter of one run, read from TOML, validated once, then immutable.
// Keys, defaults and units are listed in README "Scene keys"; kScene keys below is the
// authoritative list. Errors throw InputError naming the key, the value and what is allowed.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

namespace granudiff {

struct AgitationParams {
  double gamma;                  // background damping rate: force -m gamma v
  double Gamma;                  // kick strength: impulse sqrt(Gamma dt) R per step, <R . R> = 1
  std::string noise = "uniform"; // distribution of R: "uniform" or "gaussian"
};

// What a stepper is built from (the [integrator] section).
struct StepperOptions {
  std::string name = "verlet";
  double dt = 5e-4;
  // arkode only
  // "lie" (the default: reproduces the defining free-disk AR(1), see integrators/arkode_erk.hpp)
  // or "strang": how the kicks are split from the ERK steps
  std::string splitting = "lie";
  std::string table = "dormand-prince";
  bool adaptive = false; // false: one fixed ERK step of dt per macro step
  double rtol = 1e-8, atol = 1e-10;
};

struct Scene {
  // [system]
  int n = 0;
  double r_small = 0.5, r_large = 0.7, mass = 1.0;
  double lx = 0, ly = 0;
  bool periodic = true;
  // [contact]
  double kn = 2e5, kt = 2e5, mu = 0.1, gamma_n = 5.0;
  // [agitation]: absent means no damping and no kicks
  std::optional<AgitationParams> agitation;
  // [initial]
  std::string placement;    // "" (explicit initial.position) or "random"
  Eigen::Array2Xd position; // explicit positions (empty with placement = "random")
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

  // Every key with its resolved value (defaults filled in), for provenance in output files.
  toml::table resolved;

  bool frictional() const { return mu > 0 && kt > 0; }
};

// All keys a scene may contain, as "section.key".
const std::vector<std::string>& scene_keys();

// Parses TOML text (origin names it in messages), applies "section.key=VALUE" overrides
// (VALUE is any TOML value; a bare word is taken as a string), and validates.
Scene parse_scene(std::string_view toml_text, const std::vector<std::string>& overrides,
                  const std::string& origin = "scene");
Scene load_scene(const std::string& path, const std::vector<std::string>& overrides);

} // namespace granudiff
