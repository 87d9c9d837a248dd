#pragma once
// A scene: every parameter of one run, read from TOML, validated once, then immutable.
// Keys, defaults and units are listed in README "Scene keys"; kScene keys below is the
// authoritative list. Errors throw InputError naming the key, the value and what is allowed.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <toml++/toml.h>

#include "integrators/stepper_options.hpp"

namespace granudiff {

// Calibration of Gamma to a target temperature (agitation.temperature;
// src/protocols/calibrate.hpp).
struct CalibrationParams {
  double temperature = 0;             // target T = m<v^2>/2, > 0
  double tolerance = 0.01;            // relative: |T - target| and 3 standard errors below this
  std::int64_t block = 2000;          // steps per measuring block
  std::int64_t warmup = 200'000;      // steps run (unmeasured) once T is within 3 tol of target
  std::int64_t max_steps = 2'000'000; // equilibration longer than this is an error
  double Gamma_max = 0; // a calibration needing more is an error (default 100 x guess)
};

struct AgitationParams {
  double gamma;                  // background damping rate: force -m gamma v
  double Gamma;                  // kick strength: impulse sqrt(Gamma dt) R per step, <R . R> = 1
                                 // (with a calibration: the free-disk guess 4 m gamma T)
  std::string noise = "uniform"; // distribution of R: "uniform" or "gaussian"
  std::optional<CalibrationParams> calibration; // set by agitation.temperature
  std::string Gamma_from; // agitation.Gamma_from: the calibrated Gamma of this run file; "" if none
};

// Quasistatic compression ([prepare]; src/protocols/compress.hpp and fire.hpp).
struct PrepareParams {
  double phi_initial = 0.4;  // area fraction of the default placement box
  double dphi = 1e-3;        // area-fraction increment of one affine step above phi_fine
  double dphi_coarse = 0.01; // ... and below phi_fine, far from jamming
  double phi_fine = 0.7;
  double force_tolerance = 1e-4;          // relaxed when max |F_i| and max |tau_i| / R_i are below
  double fire_dt = 3e-4;                  // FIRE's initial step (its largest is 10 times this)
  std::int64_t max_relax_steps = 200'000; // per relaxation; more is a compression that failed
};

// Jamming-point measurement ([jam]; src/protocols/jam.hpp).
struct JamParams {
  std::int64_t seeds = 5;           // packings, seeds run.seed, run.seed + 1, ...
  double pressure_threshold = 1e-6; // phi_J: first phi with P / Kn above this
  double pressure_stop = 1e-4;      // compression stops once P / Kn exceeds this
  double phi_max = 0.9;             // ... or phi reaches this
};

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
  double kn = 2e5, kt = 2e5, mu = 0.1, gamma_n = 5.0;
  // [agitation]: absent means no damping and no kicks
  std::optional<AgitationParams> agitation;
  // [initial]
  std::string from;         // initial.from: a packing file (granudiff prepare); "" if none
  std::string placement;    // "" (explicit initial.position or initial.from) or "random"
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
  std::int64_t checkpoint_every = 0; // run.checkpoint_every: 0 = no checkpoints
  std::int64_t equilibrate = 0;      // run.equilibrate: unmeasured steps before production
  // [prepare], [jam]
  PrepareParams prepare;
  JamParams jam;

  // Every key with its resolved value (defaults filled in), for provenance in output files.
  toml::table resolved;

  bool frictional() const { return mu > 0 && kt > 0; }
  // Total area of the disks (N/2 small, N - N/2 large).
  double disk_area() const;
};

// All keys a scene may contain, as "section.key".
const std::vector<std::string>& scene_keys();

// Parses TOML text (origin names it in messages), applies "section.key=VALUE" overrides
// (VALUE is any TOML value; a bare word is taken as a string), and validates for `purpose`:
// run needs run.steps and a box (system.box, or initial.from); prepare needs system.phi; prepare
// and jam place the disks themselves (random placement unless initial.position is given) in
// system.box or, by default, the seed-shaped box of area fraction prepare.phi_initial.
Scene parse_scene(std::string_view toml_text, const std::vector<std::string>& overrides,
                  const std::string& origin = "scene", ScenePurpose purpose = ScenePurpose::run);
Scene load_scene(const std::string& path, const std::vector<std::string>& overrides,
                 ScenePurpose purpose = ScenePurpose::run);

// The seed's box shape Lx : Ly = 57 : 102 (small diameters), scaled so that disks of total area
// `disk_area` cover the fraction `phi`.
std::pair<double, double> seed_box(double disk_area, double phi);

// Geometry checks that need the box (it may come from a packing file): the disks must cover less
// than 0.9069 of it, and a periodic side must exceed twice the listing range. InputError naming
// system.box otherwise.
void validate_box(const Scene& scene);

// The close-packing fraction of disks, pi / (2 sqrt 3), an upper bound for every area fraction.
inline constexpr double kClosePacking = 0.9069;

} // namespace granudiff
