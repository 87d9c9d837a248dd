#include "src/scene/scene.hpp"

#include "src/core/errors.hpp"
#include "src/scene/key_catalogue.hpp"
#include "src/scene/reader.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

namespace granudiff {

namespace {

// The keys of [system], [contact], [agitation] (but its calibration keys), [initial],
// [neighbours] and [run]. The other sections' keys are declared beside their readers (see
// scene.hpp).
const Key kN{"system.n", required, "number of disks, >= 2; first half small, second half large"};
const Key kRadii{"system.radii",
                 {0.5, 0.7},
                 "[small, large] radius, > 0 and small <= large (the first half of the disks "
                 "is small)"};
const Key kMass{"system.mass", 1.0, "mass of every disk, > 0"};
const Key kBox{"system.box", derived("- (57 : 102 box at prepare.phi_initial)"),
               "[Lx, Ly]; needed by a run without initial.from or system.phi; disks cover < "
               "0.9069; a periodic side > 2 (2 R_large + skin); not with initial.from"};
const Key kPhi{"system.phi", derived("-"),
               "target area fraction, in (0, 0.9069): prepare compresses to it (required "
               "there); a run from initial.from must match its packing"};
const Key kPeriodic{"system.periodic", true,
                    "periodic box with minimum image; false: open space (the box only bounds "
                    "the initial positions)"};

const Key kNormal{"contact.normal", "hertz",
                  "the normal force law: hertz, F = Kn delta^(3/2), or another of README "
                  "\"Normal laws\""};
const Key kKn{"contact.kn", 2e5,
              "normal stiffness Kn, > 0 (hertz: force/length^(3/2); hooke: force/length)"};
const Key kKt{"contact.kt", 2e5, "Mindlin constant Kt, >= 0 (0: frictionless, no history)"};
const Key kMu{"contact.mu", 0.1, "friction coefficient, >= 0 (0: frictionless, no history)"};
const Key kGammaN{"contact.gamma_n", 5.0, "normal damping, >= 0"};

const Key kGamma{"agitation.gamma", 1.0,
                 "background damping rate, > 0 (section absent: no damping, no kicks)"};
const Key kKick{"agitation.Gamma", derived("required (or temperature, or Gamma_from)"),
                "kick strength, >= 0"};
const Key kGammaFrom{"agitation.Gamma_from", derived("-"),
                     "instead of Gamma: a run file whose calibrated Gamma the run uses (read by "
                     "the run layer)"};
const Key kNoise{"agitation.noise", "uniform",
                 "\"uniform\" (bounded, the seed's) or \"gaussian\" kicks"};

const Key kPosition{"initial.position", derived("-"),
                    "[[x, y], ...]: n pairs inside [0, Lx) x [0, Ly), no overlaps"};
const Key kPlacement{"initial.placement", derived("- (\"random\" where disks are compressed)"),
                     "\"random\": random sequential placement without overlap (instead of "
                     "position)"};
const Key kFrom{"initial.from", derived("-"),
                "a packing file from granudiff prepare (run only; excludes position, placement "
                "and system.box)"};
const Key kVelocity{"initial.velocity", "zeros", "[[vx, vy], ...], n pairs"};
const Key kOmega{"initial.omega", "zeros", "[w, ...], n spins"};

const Key kSkin{"neighbours.skin", 0.3,
                "Verlet-list skin, > 0; rebuilt when a disk moved more than skin / 2"};

const Key kSteps{"run.steps", derived("required for run; else 0"),
                 "number of steps (of production, after a calibration), >= 0"};
const Key kSeed{"run.seed", derived("required with [agitation] or random placement; else 0"),
                "64-bit seed, >= 0 (never chosen silently)"};
const Key kTrajectoryEvery{"run.trajectory_every", 0,
                           "write a trajectory frame every k steps, >= 0 (0: none)"};
const Key kCheckEvery{"run.check_every", 100,
                      "stability check (and thermo sample) every k steps, >= 1"};
const Key kCheckpointEvery{"run.checkpoint_every", 0,
                           "write a checkpoint every k steps, >= 0 (0: none)"};
const Key kEquilibrate{"run.equilibrate", 0,
                       "steps run at fixed Gamma and not measured before production, >= 0"};

// The one of Gamma, temperature and Gamma_from that a scene gives.
void read_kick_strength(Reader& in, const Scene& s, AgitationParams& a) {
  const std::string kTemperature = "agitation.temperature"; // src/scene/calibration_params
  const bool by_temperature = in.has(kTemperature), by_file = in.has(kGammaFrom),
             by_value = in.has(kKick);
  if (by_temperature + by_file + by_value > 1) {
    // Name the calibrated or file-given one, with the other beside it; a later --set adds a
    // key and replaces no other, so the hint is --unset.
    const std::string named = by_temperature ? kTemperature : kGammaFrom.name();
    const std::string other = by_value ? kKick.name() : kGammaFrom.name();
    throw InputError(named, in.shown(named),
                     "give exactly one of agitation.Gamma, agitation.temperature and "
                     "agitation.Gamma_from (also given: " +
                         other + " = " + in.shown(other) +
                         "; a --set adds a key and replaces no other: remove one with --unset " +
                         named + " or --unset " + other + ")");
  }
  if (!by_temperature) refuse_calibration_keys(in);
  if (by_temperature) {
    a.calibration = read_calibration(in, s.mass, a.gamma);
    // The free-disk value T = Gamma / (4 m gamma) is the first guess (models/agitation.hpp).
    a.Gamma = free_disk_Gamma(s.mass, a.gamma, a.calibration->temperature);
  } else if (by_file) {
    a.Gamma_from = in.string(kGammaFrom, std::nullopt);
    if (a.Gamma_from.empty())
      throw InputError(kGammaFrom.name(), "\"\"", "must name a run file (a calibrated run)");
    a.Gamma = std::numeric_limits<double>::quiet_NaN(); // the run layer reads the file
  } else {
    if (!by_value)
      throw InputError(kKick.name(), "(missing)",
                       "a number is required (or agitation.temperature, to calibrate Gamma, or "
                       "agitation.Gamma_from, to take it from a calibrated run)");
    a.Gamma = in.number(kKick, std::nullopt);
    in.require(a.Gamma >= 0 && std::isfinite(a.Gamma), kKick, a.Gamma, "must be >= 0");
  }
}

void read_agitation(Reader& in, Scene& s) {
  AgitationParams a;
  a.gamma = in.number(kGamma);
  in.require(a.gamma > 0 && std::isfinite(a.gamma), kGamma, a.gamma, "must be > 0");
  read_kick_strength(in, s, a);
  a.noise = in.string(kNoise);
  if (a.noise != "uniform" && a.noise != "gaussian")
    throw InputError(kNoise.name(), "\"" + a.noise + "\"", "must be \"uniform\" or \"gaussian\"");
  s.agitation = a;
}

Scene read_scene(toml::table table, ScenePurpose purpose) {
  reject_unknown_keys(table);
  Reader in(table);
  Scene s;
  const bool run = purpose == ScenePurpose::run;

  const std::int64_t n = in.integer(kN);
  in.require(n >= 2 && n <= 100'000'000, kN, double(n), "must be an integer >= 2");
  s.n = static_cast<int>(n);
  const auto radii = in.numbers(kRadii, 2);
  s.r_small = radii[0];
  s.r_large = radii[1];
  in.require(s.r_small > 0 && std::isfinite(s.r_small), "system.radii[0]", s.r_small,
             "must be > 0");
  in.require(s.r_large > 0 && std::isfinite(s.r_large), "system.radii[1]", s.r_large,
             "must be > 0");
  if (s.r_small > s.r_large)
    throw InputError(kRadii.name(), in.shown(kRadii),
                     "must be [small, large]: the first half of the disks is small, the second "
                     "half large (give the smaller radius first; equal radii are allowed)");
  s.mass = in.number(kMass);
  in.require(s.mass > 0 && std::isfinite(s.mass), kMass, s.mass, "must be > 0");
  s.periodic = in.boolean(kPeriodic);
  if (in.has(kPhi)) {
    s.phi = in.number(kPhi, std::nullopt);
    in.require(*s.phi > 0 && *s.phi < kClosePacking, kPhi, *s.phi,
               "must be > 0 and below the close-packing fraction 0.9069 of disks");
  }
  if (purpose == ScenePurpose::prepare && !s.phi)
    throw InputError(kPhi.name(), "(missing)",
                     "a number is required: the area fraction that prepare compresses to");
  // The disks are compressed from an initial box (prepare, jam, and a run at system.phi without
  // a packing, which the run layer prepares in-process the same way).
  const bool compressed = !run || (s.phi && !in.has(kFrom));
  if (compressed && !s.periodic)
    throw InputError(kPeriodic.name(), "false",
                     run ? "a run at system.phi without initial.from is prepared by compressing "
                           "a periodic box: must be true"
                         : "prepare and jam compress a periodic box: must be true");

  // [prepare] and [jam] are read where they are used, and validated wherever given.
  if (compressed || in.has_section("prepare")) s.prepare = read_prepare(in);
  if (purpose == ScenePurpose::jam || in.has_section("jam")) s.jam = read_jam(in);

  s.normal = in.string(kNormal);
  if (const auto& laws = normal_law_names();
      std::find(laws.begin(), laws.end(), s.normal) == laws.end()) {
    std::string allowed;
    for (const std::string& law : laws)
      allowed += (allowed.empty() ? "" : ", ") + law;
    throw InputError(kNormal.name(), in.shown(kNormal), "must be one of " + allowed);
  }
  s.kn = in.number(kKn);
  in.require(s.kn > 0 && std::isfinite(s.kn), kKn, s.kn, "must be > 0");
  s.kt = in.number(kKt);
  in.require(s.kt >= 0 && std::isfinite(s.kt), kKt, s.kt, "must be >= 0");
  s.mu = in.number(kMu);
  in.require(s.mu >= 0 && std::isfinite(s.mu), kMu, s.mu, "must be >= 0");
  s.gamma_n = in.number(kGammaN);
  in.require(s.gamma_n >= 0 && std::isfinite(s.gamma_n), kGammaN, s.gamma_n, "must be >= 0");

  if (in.has_section("agitation")) read_agitation(in, s);

  // Where the disks start: a packing file (box and positions from it), explicit positions, or
  // random placement; the box is system.box or, where the disks are compressed, the
  // seed-shaped box.
  if (in.has(kFrom)) {
    s.from = in.string(kFrom, std::nullopt);
    if (!run)
      throw InputError(kFrom.name(), "\"" + s.from + "\"",
                       "is for run: prepare and jam place the disks themselves");
    if (in.has(kPosition) || in.has(kPlacement))
      throw InputError(kFrom.name(), "\"" + s.from + "\"",
                       "excludes initial.position and initial.placement (the positions come "
                       "from the packing)");
    if (in.has(kBox))
      throw InputError(kBox.name(), in.shown(kBox),
                       "must not be given with initial.from: the box comes from the packing");
  } else {
    if (in.has(kBox)) {
      const auto box = in.numbers(kBox, 2);
      s.lx = box[0];
      s.ly = box[1];
      in.require(s.lx > 0 && std::isfinite(s.lx), "system.box[0]", s.lx, "must be > 0");
      in.require(s.ly > 0 && std::isfinite(s.ly), "system.box[1]", s.ly, "must be > 0");
    } else if (compressed) {
      std::tie(s.lx, s.ly) = seed_box(s.disk_area(), s.prepare.phi_initial);
      in.record(kBox, {s.lx, s.ly});
    } else {
      throw InputError(kBox.name(), "(missing)",
                       "must be an array of 2 numbers [Lx, Ly] (or set initial.from to a "
                       "packing made by granudiff prepare, or system.phi to prepare one)");
    }
    if (compressed && !in.has(kPosition) && !in.has(kPlacement))
      in.string(kPlacement, std::string("random")); // the seed's protocol
    if (!in.has(kPosition) && !in.has(kPlacement))
      throw InputError(kPosition.name(), "(missing)",
                       "give n pairs [x, y], set initial.placement = \"random\", or set "
                       "initial.from to a packing");
    s.placement = in.has(kPosition) ? "" : in.string(kPlacement, std::nullopt);
    if (!s.placement.empty() && s.placement != "random")
      throw InputError(kPlacement.name(), "\"" + s.placement + "\"", "must be \"random\"");
    if (s.placement.empty()) {
      s.position = in.points(kPosition, s.n);
      for (int i = 0; i < s.n; ++i) {
        const double x = s.position(0, i), y = s.position(1, i);
        if (!(x >= 0 && x < s.lx && y >= 0 && y < s.ly))
          throw InputError("initial.position[" + std::to_string(i) + "]",
                           "[" + std::to_string(x) + ", " + std::to_string(y) + "]",
                           "must lie in the box [0, " + std::to_string(s.lx) + ") x [0, " +
                               std::to_string(s.ly) + ")");
      }
    }
  }
  s.velocity = in.points(kVelocity, s.n);
  s.omega = in.scalars(kOmega, s.n);
  if (!s.velocity.allFinite()) throw InputError(kVelocity.name(), "(non-finite)", "must be finite");
  if (!s.omega.allFinite()) throw InputError(kOmega.name(), "(non-finite)", "must be finite");
  if ((s.velocity == 0).all()) s.velocity.resize(2, 0); // empty: zeros (scene.hpp)
  if ((s.omega == 0).all()) s.omega.resize(0);

  s.integrator = read_stepper_options(in);
  s.skin = in.number(kSkin);
  in.require(s.skin > 0 && std::isfinite(s.skin), kSkin, s.skin, "must be > 0");

  s.steps = in.integer(kSteps, run ? std::nullopt : std::optional<std::int64_t>(0));
  in.require(s.steps >= 0, kSteps, double(s.steps), "must be >= 0");
  // A seed is never chosen silently: required whenever the run draws random numbers; a run that
  // draws none records seed 0 (unused).
  const bool needs_seed = s.agitation.has_value() || s.placement == "random";
  if (needs_seed && !in.has(kSeed))
    throw InputError(
        kSeed.name(), "(missing)",
        "an integer >= 0 is required with [agitation] or initial.placement = \"random\"");
  const std::int64_t seed = in.integer(kSeed, 0);
  in.require(seed >= 0, kSeed, double(seed), "must be an integer >= 0");
  s.seed = static_cast<std::uint64_t>(seed);
  s.has_seed = needs_seed || seed != 0;
  s.trajectory_every = in.integer(kTrajectoryEvery);
  in.require(s.trajectory_every >= 0, kTrajectoryEvery, double(s.trajectory_every),
             "must be >= 0 (0: no trajectory)");
  s.check_every = in.integer(kCheckEvery);
  in.require(s.check_every >= 1, kCheckEvery, double(s.check_every), "must be >= 1");
  s.checkpoint_every = in.integer(kCheckpointEvery);
  in.require(s.checkpoint_every >= 0, kCheckpointEvery, double(s.checkpoint_every),
             "must be >= 0 (0: no checkpoints)");
  s.equilibrate = in.integer(kEquilibrate);
  in.require(s.equilibrate >= 0, kEquilibrate, double(s.equilibrate), "must be >= 0 steps");
  if (run) s.observers = read_observers(in);
  s.observer_sections = read_observer_sections(in, ObserverContext{s.check_every}, run);
  // The calibration record compares the production temperature (/thermo) with its target.
  if (run && s.agitation && s.agitation->calibration &&
      std::find(s.observers.begin(), s.observers.end(), "thermo") == s.observers.end())
    throw InputError("run.observers", in.shown("run.observers"),
                     "must list \"thermo\" with agitation.temperature (the calibration checks the "
                     "production temperature)");
  if (s.agitation && s.agitation->calibration && s.agitation->calibration->block < s.check_every)
    throw InputError("agitation.calibration_block", std::to_string(s.agitation->calibration->block),
                     "must be at least run.check_every = " + std::to_string(s.check_every) +
                         " (temperature is sampled at the checks)");

  if (s.from.empty()) {
    validate_box(s.model_params(), s.lx, s.ly, s.periodic);
    const double phi_box = s.disk_area() / (s.lx * s.ly);
    if (s.phi && compressed && purpose != ScenePurpose::jam && *s.phi < phi_box * (1 - 1e-12))
      throw InputError(kPhi.name(), show_number(*s.phi),
                       "must be at least the area fraction " + show_number(phi_box) +
                           " of the initial box (prepare.phi_initial or system.box): prepare "
                           "only compresses");
    if (purpose == ScenePurpose::jam && s.jam.phi_max <= phi_box)
      throw InputError("jam.phi_max", show_number(s.jam.phi_max),
                       "must exceed the area fraction " + show_number(phi_box) +
                           " of the initial box (prepare.phi_initial or system.box)");
  }
  s.resolved = std::move(table);
  return s;
}

} // namespace

double Scene::disk_area() const {
  return area_of_disks(n, r_small, r_large);
}

std::pair<double, double> seed_box(double disk_area, double phi) {
  const double area = disk_area / phi;
  const double lx = std::sqrt(area * 57.0 / 102.0);
  return {lx, area / lx};
}

Scene parse_scene(std::string_view toml_text, const SceneEdits& edits, const std::string& origin,
                  ScenePurpose purpose) {
  toml::table table;
  try {
    table = toml::parse(toml_text, origin);
  } catch (const toml::parse_error& e) {
    std::ostringstream where;
    where << e.source().begin;
    throw InputError(origin + ": TOML syntax error at " + where.str() + ": " +
                     std::string(e.description()));
  }
  apply_edits(table, edits);
  return read_scene(std::move(table), purpose);
}

Scene load_scene(const std::string& path, const SceneEdits& edits, ScenePurpose purpose) {
  std::ifstream file(path);
  if (!file) throw InputError("scene", path, "cannot be read (no such file or no permission)");
  std::stringstream text;
  text << file.rdbuf();
  return parse_scene(text.str(), edits, path, purpose);
}

} // namespace granudiff
