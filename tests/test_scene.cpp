// Scene parsing and validation (src/scene/scene.hpp), and what the built model pays for.
//
// Reference: the documented defaults and rules of src/scene/scene.cpp / README "Scene keys"; every
// bad input must throw granudiff::InputError whose one-line message names the key, the value given
// and what is allowed ("key = value: allowed"). Exact string checks (Contains).
#include "src/core/errors.hpp"
#include "src/run/run_scene.hpp"
#include "src/scene/key_catalogue.hpp"
#include "src/scene/reader.hpp"
#include "src/scene/scene.hpp"
#include "tests/problems/steppers.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

using namespace granudiff;
using Catch::Matchers::Contains;

namespace {

// A minimal valid scene: only the required keys. Pieces can be swapped out by the tests.
struct Text {
  std::string system = "n = 2\nbox = [10.0, 10.0]\nperiodic = false\n";
  std::string contact;
  std::string agitation; // "" means no [agitation] section
  std::string initial = "position = [[4.0, 5.0], [5.3, 5.0]]\n";
  std::string integrator;
  std::string run = "steps = 10\n";
  std::string extra; // more sections

  std::string str() const {
    std::string t = "[system]\n" + system;
    if (!contact.empty()) t += "[contact]\n" + contact;
    if (!agitation.empty()) t += "[agitation]\n" + agitation;
    t += "[initial]\n" + initial;
    if (!integrator.empty()) t += "[integrator]\n" + integrator;
    t += "[run]\n" + run + extra;
    return t;
  }
};

// The InputError message of parsing `text` with `sets`, or a marker when nothing was thrown.
std::string error_of(const std::string& text, const SceneEdits& edits = {},
                     ScenePurpose purpose = ScenePurpose::run) {
  try {
    parse_scene(text, edits, "test.toml", purpose);
  } catch (const InputError& e) {
    const std::string m = e.what();
    CHECK(m.find('\n') == std::string::npos); // one line
    return m;
  }
  return "(no error thrown)";
}
std::string error_of(const Text& t, const SceneEdits& edits = {}) {
  return error_of(t.str(), edits);
}

double resolved_number(const Scene& s, const char* path) {
  const auto node = toml::at_path(s.resolved, path);
  REQUIRE(node);
  if (auto v = node.value_exact<double>()) return *v;
  const auto i = node.value_exact<std::int64_t>();
  REQUIRE(i);
  return static_cast<double>(*i);
}

} // namespace

// Reference: the defaults listed in src/scene/scene.hpp (Scene member initialisers) and scene.cpp.
TEST_CASE("scene: defaults are filled in and recorded in Scene::resolved", "[scene]") {
  const Scene s = parse_scene(Text{}.str(), {});
  CHECK(s.n == 2);
  CHECK(s.r_small == 0.5);
  CHECK(s.r_large == 0.7);
  CHECK(s.mass == 1.0);
  CHECK(s.kn == 2e5);
  CHECK(s.kt == 2e5);
  CHECK(s.mu == 0.1);
  CHECK(s.gamma_n == 5.0);
  CHECK(!s.agitation);
  CHECK(s.integrator.stepper == StepperKind::verlet);
  CHECK(s.integrator.dt == 5e-4);
  CHECK(s.skin == 0.3);
  CHECK(s.steps == 10);
  CHECK(s.check_every == 100);
  CHECK(s.trajectory_every == 0);
  CHECK(!s.has_seed);
  CHECK((s.velocity == 0).all());
  CHECK((s.omega == 0).all());

  CHECK(resolved_number(s, "contact.kn") == 2e5);
  CHECK(resolved_number(s, "contact.kt") == 2e5);
  CHECK(resolved_number(s, "contact.mu") == 0.1);
  CHECK(resolved_number(s, "contact.gamma_n") == 5.0);
  CHECK(resolved_number(s, "system.mass") == 1.0);
  CHECK(resolved_number(s, "system.radii[0]") == 0.5);
  CHECK(resolved_number(s, "system.radii[1]") == 0.7);
  CHECK(resolved_number(s, "integrator.dt") == 5e-4);
  CHECK(resolved_number(s, "neighbours.skin") == 0.3);
  CHECK(resolved_number(s, "run.check_every") == 100);
  CHECK(resolved_number(s, "run.trajectory_every") == 0);
  CHECK(toml::at_path(s.resolved, "integrator.stepper").value<std::string>() == "verlet");
  CHECK(toml::at_path(s.resolved, "system.periodic").value<bool>() == false);
  // Every resolved key is a known key.
  const auto& keys = scene_keys();
  for (auto&& [section, node] : s.resolved)
    for (auto&& [name, value] : *node.as_table()) {
      const std::string key = std::string(section.str()) + "." + std::string(name.str());
      CAPTURE(key);
      CHECK(std::find(keys.begin(), keys.end(), key) != keys.end());
    }

  SECTION("[agitation] defaults: gamma = 1, uniform noise") {
    Text t;
    t.agitation = "Gamma = 2.5\n";
    t.run += "seed = 11\n";
    const Scene a = parse_scene(t.str(), {});
    REQUIRE(a.agitation);
    CHECK(a.agitation->gamma == 1.0);
    CHECK(a.agitation->Gamma == 2.5);
    CHECK(a.agitation->noise == "uniform");
    CHECK(a.seed == 11u);
    CHECK(a.has_seed);
    CHECK(resolved_number(a, "agitation.gamma") == 1.0);
    CHECK(toml::at_path(a.resolved, "agitation.noise").value<std::string>() == "uniform");
  }
}

TEST_CASE("scene: --set overrides - bare words as strings - TOML integers as numbers", "[scene]") {
  SECTION("overrides replace and add keys and sections; resolved shows them") {
    const Scene s = parse_scene(Text{}.str(), {"contact.mu=0.3", "initial.velocity=[[1,0],[-1,0]]",
                                               "integrator.stepper=verlet", "run.steps=7",
                                               "neighbours.skin=0.25"});
    CHECK(s.mu == 0.3);
    CHECK(s.velocity(0, 0) == 1.0);
    CHECK(s.velocity(0, 1) == -1.0);
    CHECK(s.velocity(1, 0) == 0.0);
    CHECK(s.integrator.stepper == StepperKind::verlet);
    CHECK(s.steps == 7);
    CHECK(s.skin == 0.25);
    CHECK(resolved_number(s, "contact.mu") == 0.3);
    CHECK(toml::at_path(s.resolved, "integrator.stepper").value<std::string>() == "verlet");
  }
  SECTION("a later override wins; an override can open the [agitation] section") {
    const Scene s = parse_scene(
        Text{}.str(), {"contact.mu=0.3", "contact.mu=0.4", "agitation.Gamma=2", "run.seed=5"});
    CHECK(s.mu == 0.4);
    REQUIRE(s.agitation);
    CHECK(s.agitation->Gamma == 2.0);
    CHECK(s.seed == 5);
  }
  SECTION("a bare word that is not a valid TOML value is taken as a string") {
    CHECK_THAT(error_of(Text{}, {"run.steps=many"}),
               Contains("run.steps") && Contains("many") && Contains("must be an integer"));
    CHECK_THAT(error_of(Text{}, {"integrator.stepper=leapfrog"}),
               Contains("integrator.stepper") && Contains("leapfrog"));
  }
  SECTION("malformed --set") {
    for (const std::string bad :
         {"contact.mu", "mu=0.3", "contact.mu.x=1", ".mu=1", "contact.=1"}) {
      CAPTURE(bad);
      CHECK_THAT(error_of(Text{}, {bad}),
                 Contains("--set") && Contains(bad) && Contains("section.key=VALUE"));
    }
  }
  SECTION("TOML integers are accepted wherever a number is expected") {
    Text t;
    t.system = "n = 2\nbox = [10, 12]\nperiodic = false\nradii = [1, 2]\nmass = 3\n";
    t.contact = "kn = 100000\nkt = 0\nmu = 1\ngamma_n = 0\n";
    t.initial = "position = [[2, 5], [6, 5]]\nvelocity = [[1, 0], [0, -1]]\nomega = [0, 2]\n";
    t.integrator = "dt = 1\n";
    t.extra = "[neighbours]\nskin = 1\n";
    t.agitation = "gamma = 2\nGamma = 3\n";
    t.run += "seed = 1\n";
    const Scene s = parse_scene(t.str(), {});
    CHECK(s.lx == 10.0);
    CHECK(s.ly == 12.0);
    CHECK(s.r_small == 1.0);
    CHECK(s.r_large == 2.0);
    CHECK(s.mass == 3.0);
    CHECK(s.kn == 1e5);
    CHECK(s.kt == 0.0);
    CHECK(s.mu == 1.0);
    CHECK(s.gamma_n == 0.0);
    CHECK(s.position(0, 1) == 6.0);
    CHECK(s.velocity(1, 1) == -1.0);
    CHECK(s.omega[1] == 2.0);
    CHECK(s.integrator.dt == 1.0);
    CHECK(s.skin == 1.0);
    CHECK(s.agitation->gamma == 2.0);
    CHECK(s.agitation->Gamma == 3.0);
  }
}

// Reference: the message format "key = value: allowed" of InputError, one line, naming the key,
// the offending value and the rule.
TEST_CASE("scene: each bad input throws InputError naming key and value and what is allowed",
          "[scene]") {
  SECTION("unknown key and unknown section") {
    Text t;
    t.contact = "kn = 1e5\nfriction = 0.25\n";
    CHECK_THAT(error_of(t), Contains("contact.friction") && Contains("= 0.25:") &&
                                Contains("unknown key") && Contains("kn, kt, mu, gamma_n"));
    CHECK_THAT(error_of(Text{}, {"system.radius=0.5"}),
               Contains("system.radius") && Contains("0.5") && Contains("unknown key"));
    t = Text{};
    t.extra = "[walls]\nk = 1\n";
    CHECK_THAT(error_of(t), Contains("[walls]") && Contains("unknown section") &&
                                Contains("system, contact, agitation"));
    CHECK_THAT(error_of("title = \"x\"\n" + Text{}.str()),
               Contains("title") && Contains("\"x\"") && Contains("sections"));
  }

  SECTION("missing values") {
    Text t;
    t.system = "box = [10.0, 10.0]\nperiodic = false\n";
    CHECK_THAT(error_of(t),
               Contains("system.n") && Contains("(missing)") && Contains("an integer is required"));
    t = Text{};
    t.system = "n = 2\nperiodic = false\n";
    CHECK_THAT(error_of(t),
               Contains("system.box") && Contains("(missing)") && Contains("array of 2 numbers"));
    t = Text{};
    t.run = "check_every = 10\n";
    CHECK_THAT(error_of(t), Contains("run.steps") && Contains("(missing)"));
    t = Text{};
    t.agitation = "gamma = 1.0\n";
    t.run += "seed = 3\n";
    CHECK_THAT(error_of(t), Contains("agitation.Gamma") && Contains("(missing)") &&
                                Contains("a number is required"));
    t = Text{};
    t.agitation = "Gamma = 1.0\n";
    CHECK_THAT(error_of(t), Contains("run.seed") && Contains("(missing)"));
    t = Text{};
    t.initial = "placement = \"random\"\n";
    CHECK_THAT(error_of(t), Contains("run.seed") && Contains("(missing)"));
    t = Text{};
    t.initial = "velocity = [[1.0, 0.0], [0.0, 0.0]]\n";
    CHECK_THAT(error_of(t),
               Contains("initial.position") && Contains("(missing)") && Contains("placement"));
  }

  SECTION("wrong types") {
    CHECK_THAT(error_of(Text{}, {"system.n=2.5"}),
               Contains("system.n") && Contains("2.5") && Contains("must be an integer"));
    CHECK_THAT(error_of(Text{}, {"contact.kn=\"stiff\""}),
               Contains("contact.kn") && Contains("stiff") && Contains("must be a number"));
    CHECK_THAT(error_of(Text{}, {"system.periodic=1"}),
               Contains("system.periodic") && Contains("1") && Contains("true or false"));
    CHECK_THAT(error_of(Text{}, {"system.box=[10.0]"}),
               Contains("system.box") && Contains("10") && Contains("array of 2 numbers"));
    CHECK_THAT(error_of(Text{}, {"system.radii=0.5"}),
               Contains("system.radii") && Contains("0.5") && Contains("array of 2 numbers"));
    CHECK_THAT(error_of(Text{}, {"integrator.stepper=3"}),
               Contains("integrator.stepper") && Contains("3") && Contains("must be a string"));
    CHECK_THAT(error_of(Text{}, {"initial.velocity=[[1,0]]"}),
               Contains("initial.velocity") && Contains("2 pairs"));
    CHECK_THAT(error_of(Text{}, {"initial.position=[[4.0, 5.0], [5.5]]"}),
               Contains("initial.position[1]") && Contains("5.5") && Contains("pairs [x, y]"));
    CHECK_THAT(error_of(Text{}, {"initial.omega=[1.0]"}),
               Contains("initial.omega") && Contains("array of 2 numbers"));
    CHECK_THAT(error_of(Text{}, {"run.seed=-1"}),
               Contains("run.seed") && Contains("-1") && Contains(">= 0"));
  }

  SECTION("values out of range") {
    struct Case {
      std::string set, key, value, allowed;
    };
    const std::vector<Case> cases = {
        {"contact.kn=0", "contact.kn", "= 0", "must be > 0"},
        {"contact.kn=-1e5", "contact.kn", "-100000", "must be > 0"},
        {"contact.kn=nan", "contact.kn", "nan", "must be > 0"},
        {"contact.kt=-1", "contact.kt", "-1", "must be >= 0"},
        {"contact.mu=-0.1", "contact.mu", "-0.1", "must be >= 0"},
        {"contact.gamma_n=-5", "contact.gamma_n", "-5", "must be >= 0"},
        {"integrator.dt=0", "integrator.dt", "= 0", "must be > 0"},
        {"integrator.dt=-1e-4", "integrator.dt", "-0.0001", "must be > 0"},
        {"integrator.dt=inf", "integrator.dt", "inf", "must be > 0"},
        {"system.radii=[0.0, 0.7]", "system.radii[0]", "= 0", "must be > 0"},
        {"system.radii=[0.5, -0.7]", "system.radii[1]", "-0.7", "must be > 0"},
        {"system.mass=0", "system.mass", "= 0", "must be > 0"},
        {"system.n=1", "system.n", "= 1", ">= 2"},
        {"system.n=-3", "system.n", "-3", ">= 2"},
        {"system.box=[0, 10]", "system.box[0]", "= 0", "must be > 0"},
        {"neighbours.skin=0", "neighbours.skin", "= 0", "must be > 0"},
        {"run.steps=-1", "run.steps", "-1", ">= 0"},
        {"run.check_every=0", "run.check_every", "= 0", ">= 1"},
        {"run.trajectory_every=-2", "run.trajectory_every", "-2", ">= 0"},
        {"agitation.Gamma=-1", "agitation.Gamma", "-1", ">= 0"},
        {"agitation.gamma=0", "agitation.gamma", "= 0", "must be > 0"},
        {"agitation.noise=levy", "agitation.noise", "levy", "\"uniform\" or \"gaussian\""},
        {"initial.placement=lattice", "initial.placement", "lattice", "\"random\""},
    };
    for (const Case& c : cases) {
      CAPTURE(c.set);
      std::vector<std::string> sets = {c.set};
      if (c.key.rfind("agitation", 0) == 0) {
        if (c.key != "agitation.Gamma") sets.push_back("agitation.Gamma=1");
        sets.push_back("run.seed=1");
      }
      Text t;
      if (c.key == "initial.placement") t.initial = ""; // positions would take precedence
      CHECK_THAT(error_of(t, sets),
                 Contains(c.key + " ") && Contains(c.value) && Contains(c.allowed));
    }
  }

  SECTION("initial positions outside the box [0, lx) x [0, ly)") {
    for (const std::string pos :
         {"[[-0.1, 5.0], [5.3, 5.0]]", "[[4.0, 5.0], [10.0, 5.0]]", "[[4.0, 5.0], [5.3, 11.5]]"}) {
      CAPTURE(pos);
      CHECK_THAT(error_of(Text{}, {"initial.position=" + pos}),
                 Contains("initial.position[") && Contains("must lie in the box [0, 10"));
    }
    CHECK_THAT(error_of(Text{}, {"initial.position=[[4.0, 5.0], [5.3, 11.5]]"}),
               Contains("initial.position[1]") && Contains("11.5"));
  }

  SECTION("a box too small for the disks") {
    // Area: 2 disks cover pi (0.25 + 0.49) = 2.325 > 0.9069 * 1.6^2 = 2.322.
    Text t;
    t.system = "n = 2\nbox = [1.6, 1.6]\nperiodic = false\n";
    t.initial = "position = [[0.4, 0.8], [1.2, 0.8]]\n";
    CHECK_THAT(error_of(t), Contains("system.box") && Contains("1.6") && Contains("too small") &&
                                Contains("0.9069"));
    // Periodic sides must exceed 2 (2 R_large + skin) = 3.4 for n > 2 (minimum image unique).
    t.system = "n = 3\nbox = [3.3, 20.0]\nperiodic = true\n";
    t.initial = "position = [[1.0, 2.0], [1.0, 8.0], [1.0, 14.0]]\n";
    CHECK_THAT(error_of(t), Contains("system.box") && Contains("3.3") &&
                                Contains("periodic side") && Contains("3.4"));
    t.system = "n = 3\nbox = [3.5, 20.0]\nperiodic = true\n";
    CHECK_NOTHROW(parse_scene(t.str(), {}));
    // and 2 (2 R_large) = 2.8 for a two-disk scene, which lists its one pair without a skin.
    t.system = "n = 2\nbox = [20.0, 2.7]\nperiodic = true\n";
    t.initial = "position = [[4.0, 1.0], [8.0, 1.0]]\n";
    CHECK_THAT(error_of(t), Contains("system.box") && Contains("2.7") && Contains("2.8"));
  }

  SECTION("an unknown stepper: the message lists the valid ones") {
    const std::string m = error_of(Text{}, {"integrator.stepper=rk99"});
    CHECK_THAT(m, Contains("integrator.stepper") && Contains("rk99") && Contains("must be one of"));
    for (const auto& name : stepper_names())
      CHECK_THAT(m, Contains(name));
  }

  SECTION("TOML syntax errors name the file and the place") {
    CHECK_THAT(error_of("[system\nn = 2\n"),
               Contains("test.toml") && Contains("syntax error") && Contains("line 1"));
    CHECK_THAT(error_of(Text{}.str() + "[run]\nsteps = 3\n"),
               Contains("test.toml") && Contains("syntax error"));
  }

  SECTION("a scene file that cannot be read") {
    try {
      load_scene("/nonexistent/scene.toml", {});
      FAIL("no error thrown");
    } catch (const InputError& e) {
      CHECK_THAT(e.what(), Contains("/nonexistent/scene.toml") && Contains("cannot be read"));
    }
  }
}

// Reference: the value in a message is the value as written: 0.3 must not come back as
// 0.29999999999999999 (the shortest decimal that reads back to the same double).
TEST_CASE("scene: messages echo a float value as written", "[scene]") {
  CHECK_THAT(error_of(Text{}, {"contact.friction=0.3"}), Contains("contact.friction = 0.3:"));
  CHECK_THAT(error_of(Text{}, {"system.box=[0.3]"}), Contains("system.box = [ 0.3 ]:"));
}

// Reference: the model's convention (README "The model"): disks 0 .. N/2-1 have radius
// system.radii[0], the others radii[1], and radii[0] is the small one; equal radii are allowed.
// The minimum image is unique only if every listed pair is closer than half a side, i.e. the
// side exceeds 2 (2 R_large + skin).
TEST_CASE("scene: system.radii must be [small, large] - the periodic side uses the large radius",
          "[scene]") {
  Text t;
  t.system = "n = 4\nbox = [4.0, 40.0]\nperiodic = true\nradii = [1.5, 0.5]\n";
  t.initial = "position = [[2.0, 5.0], [2.0, 15.0], [2.0, 25.0], [2.0, 30.0]]\n";
  CHECK_THAT(error_of(t), Contains("system.radii = [ 1.5, 0.5 ]:") &&
                              Contains("must be [small, large]") &&
                              Contains("the first half of the disks is small"));
  CHECK_THAT(error_of(Text{}, {"system.radii=[0.7, 0.5]"}),
             Contains("system.radii") && Contains("[small, large]"));
  // 2 (2 * 1.5 + 0.3) = 6.6 > 4 must be rejected.
  t.system = "n = 4\nbox = [4.0, 40.0]\nperiodic = true\nradii = [0.5, 1.5]\n";
  CHECK_THAT(error_of(t), Contains("system.box") && Contains("too small") && Contains("6.6"));
  // Equal radii: a monodisperse scene.
  const Scene s = parse_scene(Text{}.str(), {"system.radii=[0.6, 0.6]"});
  CHECK(s.r_small == 0.6);
  CHECK(s.r_large == 0.6);
}

// Reference: overlapping initial disks (centre distance < R_i + R_j, minimum image when
// periodic) are rejected by build_simulation with InputError naming initial.position.
TEST_CASE("scene: build_simulation rejects overlapping initial disks", "[scene]") {
  auto build_error = [](const Scene& s) -> std::string {
    try {
      build_simulation(s);
    } catch (const InputError& e) {
      return e.what();
    }
    return "(no error thrown)";
  };
  Text t;
  t.initial = "position = [[4.0, 5.0], [5.1, 5.0]]\n"; // 1.1 < 1.2
  CHECK_THAT(build_error(parse_scene(t.str(), {})), Contains("initial.position") &&
                                                        Contains("disks 0 and 1 overlap by 0.1") &&
                                                        Contains("must not overlap"));
  // Three disks in a periodic box, disks 0 and 2 overlapping through the boundary (0.5 apart).
  t.system = "n = 3\nbox = [10.0, 10.0]\nperiodic = true\n";
  t.initial = "position = [[0.2, 5.0], [5.0, 5.0], [9.7, 5.0]]\n";
  CHECK_THAT(build_error(parse_scene(t.str(), {})),
             Contains("initial.position") && Contains("disks 0 and 2 overlap"));
  // A gap of 0.05 is accepted.
  t.system = "n = 2\nbox = [10.0, 10.0]\nperiodic = false\n";
  t.initial = "position = [[4.0, 5.0], [5.25, 5.0]]\n";
  CHECK_NOTHROW(build_simulation(parse_scene(t.str(), {})));
  // Random placement that cannot fit the disks fails with InputError too (phi = 0.8, beyond
  // random sequential packing, below the close-packing check).
  t.system = "n = 12\nbox = [4.0, 4.36]\nperiodic = true\n";
  t.initial = "placement = \"random\"\n";
  t.run += "seed = 1\n";
  CHECK_THAT(build_error(parse_scene(t.str(), {})),
             Contains("initial.placement") && Contains("no free spot"));
}

// Reference: the model carries only the features the scene uses: no history without friction,
// no neighbour list for two disks.
TEST_CASE("scene: the model pays only for what the scene uses", "[scene]") {
  for (const auto& stepper : granudiff::test::steppers_under_test()) {
    CAPTURE(stepper);
    auto run = [&](const std::vector<std::string>& sets, int steps) {
      std::vector<std::string> all = sets;
      all.push_back("integrator.stepper=" + stepper);
      all.push_back("integrator.dt=1e-5");
      all.push_back("initial.velocity=[[1.0, 0.0], [-1.0, 0.0]]");
      Simulation sim = build_simulation(parse_scene(Text{}.str(), all));
      for (int k = 0; k < steps; ++k)
        sim.stepper->step(sim.state, *sim.model);
      return sim;
    };
    DYNAMIC_SECTION("frictionless (mu = 0, or kt = 0) keeps no history, even in contact - "
                    << stepper) {
      for (const std::string set : {"contact.mu=0", "contact.kt=0"}) {
        CAPTURE(set);
        const Simulation sim = run({set}, 6000); // in contact from step 5000 to 6700
        CHECK_FALSE(sim.model->has_history());
        CHECK(sim.state.history.empty());
        Forces f;
        sim.model->evaluate(sim.state, 0.0, f);
        CHECK(f.contacts == 1);
        CHECK(f.history.empty());
        CHECK(f.slip_rate.empty());
      }
    }
    DYNAMIC_SECTION("frictional keeps one history per listed pair - " << stepper) {
      const Simulation sim = run({}, 10);
      CHECK(sim.model->has_history());
      CHECK(sim.state.history.size() == sim.state.pairs.size());
    }
    DYNAMIC_SECTION("two disks: one fixed pair and no neighbour list; three disks: a list - "
                    << stepper) {
      const Simulation two = run({}, 100);
      CHECK(two.model->neighbour_builds() == 0);
      REQUIRE(two.state.pairs.size() == 1);
      CHECK(two.state.pairs[0].i == 0);
      CHECK(two.state.pairs[0].j == 1);

      Text t;
      t.system = "n = 3\nbox = [10.0, 10.0]\nperiodic = false\n";
      t.initial = "position = [[4.0, 5.0], [5.3, 5.0], [8.0, 5.0]]\n";
      t.integrator = "stepper = \"" + stepper + "\"\n";
      Simulation three = build_simulation(parse_scene(t.str(), {}));
      CHECK(three.model->neighbour_builds() >= 1);
      for (int k = 0; k < 10; ++k)
        three.stepper->step(three.state, *three.model);
      CHECK(three.model->neighbour_builds() >= 1);
    }
  }
}

// Reference: README "Scene keys": an integer key takes an integral float (1e5, 200000.0) as that
// integer, recorded as an integer; a non-integral or out-of-range float is refused naming the key.
TEST_CASE("scene: integer keys accept integral floats and refuse others", "[scene]") {
  const Scene s = parse_scene(Text{}.str(), {"run.steps=1e5", "run.check_every=200.0",
                                             "system.n=2.0", "run.checkpoint_every=5e3"});
  CHECK(s.steps == 100000);
  CHECK(s.check_every == 200);
  CHECK(s.n == 2);
  CHECK(s.checkpoint_every == 5000);
  CHECK(toml::at_path(s.resolved, "run.steps").value_exact<std::int64_t>() == 100000);
  CHECK_FALSE(toml::at_path(s.resolved, "run.steps").value_exact<double>());
  for (const std::string bad : {"run.steps=1.5", "run.steps=100000.5", "run.seed=1e300",
                                "run.steps=inf", "run.steps=nan"}) {
    CAPTURE(bad);
    const std::string key = bad.substr(0, bad.find('='));
    CHECK_THAT(error_of(Text{}, {bad}), Contains(key + " = ") && Contains("must be an integer"));
  }
  CHECK_THAT(error_of(Text{}, {"run.steps=-1e2"}),
             Contains("run.steps = -100") && Contains(">= 0"));
}

// Reference: README "Scene keys": --unset removes a key (or a section) after the file, in
// command-line order with --set; a --set never replaces the other key of an exclusive pair.
TEST_CASE("scene: --unset removes a key before validation, in order with --set", "[scene]") {
  Text calibrated;
  calibrated.agitation = "temperature = 1.5\ncalibration_tolerance = 0.05\n";
  calibrated.run += "seed = 1\n";
  REQUIRE(parse_scene(calibrated.str(), {}).agitation->calibration);

  SECTION("a calibrated scene at a fixed Gamma: the calibration keys go with temperature") {
    const Scene s = parse_scene(
        calibrated.str(), SceneEdits{}.unset("agitation.temperature").set("agitation.Gamma=23.33"));
    REQUIRE(s.agitation);
    CHECK_FALSE(s.agitation->calibration);
    CHECK(s.agitation->Gamma == 23.33);
    CHECK_FALSE(toml::at_path(s.resolved, "agitation.temperature"));
    CHECK_FALSE(toml::at_path(s.resolved, "agitation.calibration_tolerance"));
    // Given again after the --unset, a calibration key is refused as ever.
    CHECK_THAT(error_of(calibrated, SceneEdits{}
                                        .unset("agitation.temperature")
                                        .set("agitation.Gamma=23.33")
                                        .set("agitation.calibration_block=100")),
               Contains("agitation.calibration_block") &&
                   Contains("only with agitation.temperature"));
  }
  SECTION("a set does not replace the other of an exclusive pair: the message says --unset") {
    CHECK_THAT(error_of(calibrated, {"agitation.Gamma=23.33"}),
               Contains("agitation.temperature = 1.5:") && Contains("exactly one") &&
                   Contains("agitation.Gamma = 23.33") &&
                   Contains("--unset agitation.temperature") &&
                   Contains("--unset agitation.Gamma"));
  }
  SECTION("edits apply in order") {
    CHECK(parse_scene(Text{}.str(), SceneEdits{}.set("contact.mu=0.3").unset("contact.mu")).mu ==
          0.1);
    CHECK(parse_scene(Text{}.str(), SceneEdits{}.unset("contact.mu").set("contact.mu=0.3")).mu ==
          0.3);
  }
  SECTION("a whole section; an absent key is nothing to do") {
    const Scene s = parse_scene(calibrated.str(), SceneEdits{}.unset("agitation"));
    CHECK_FALSE(s.agitation);
    CHECK(parse_scene(Text{}.str(), SceneEdits{}.unset("contact.kt")).kt == 2e5);
  }
  SECTION("an unset required key is missing") {
    CHECK_THAT(error_of(Text{}, SceneEdits{}.unset("run.steps")),
               Contains("run.steps = (missing)"));
  }
  SECTION("unknown or malformed keys are errors naming --unset") {
    CHECK_THAT(error_of(Text{}, SceneEdits{}.unset("agitation.temprature")),
               Contains("--unset = agitation.temprature:") && Contains("unknown key") &&
                   Contains("temperature"));
    CHECK_THAT(error_of(Text{}, SceneEdits{}.unset("walls")),
               Contains("--unset = walls:") && Contains("unknown section"));
    for (const std::string bad : {"contact.mu=0.3", ".mu", "contact.", "contact.mu.x", ""}) {
      CAPTURE(bad);
      CHECK_THAT(error_of(Text{}, SceneEdits{}.unset(bad)),
                 Contains("--unset") && Contains("must be section.key"));
    }
  }
}

// Reference: README "Scene keys" and "Steppers": splitting, table, adaptive, rtol and atol are
// ARKODE's; given explicitly with another stepper they are an error naming the key; their
// defaults are recorded for every stepper.
TEST_CASE("scene: ARKODE options are refused with another stepper", "[scene]") {
  const std::vector<std::string> options = {"integrator.adaptive=true", "integrator.rtol=1e-6",
                                            "integrator.atol=1e-9", "integrator.table=verner",
                                            "integrator.splitting=strang"};
  for (const auto& stepper : granudiff::test::steppers_under_test()) {
    CAPTURE(stepper);
    for (const auto& option : options) {
      CAPTURE(option);
      const std::vector<std::string> sets = {"integrator.stepper=" + stepper, option};
      if (stepper == "arkode") {
        CHECK_NOTHROW(parse_scene(Text{}.str(), sets));
      } else {
        CHECK_THAT(error_of(Text{}, sets),
                   Contains(option.substr(0, option.find('=')) + " = ") &&
                       Contains("applies to integrator.stepper = \"arkode\" only"));
      }
    }
    const Scene s = parse_scene(Text{}.str(), {"integrator.stepper=" + stepper});
    CHECK(toml::at_path(s.resolved, "integrator.table").value<std::string>() == "dormand-prince");
    CHECK(toml::at_path(s.resolved, "integrator.adaptive").value<bool>() == false);
    CHECK(resolved_number(s, "integrator.rtol") == 1e-8);
  }
  // A bad value is reported as such first (the valid names are listed), whatever the stepper.
  CHECK_THAT(error_of(Text{}, {"integrator.table=rk4"}),
             Contains("integrator.table") && Contains("must be one of"));
}

// Reference: the resolution of the same scene for `prepare` (seed-shaped box at
// prepare.phi_initial, random placement, [prepare] keys): a run at system.phi without
// initial.from resolves the same, bit for bit, so that the run layer prepares the same packing.
TEST_CASE("scene: a run at system.phi without initial.from resolves prepare's initial box",
          "[scene]") {
  const std::string text = "[system]\nn = 64\nphi = 0.8\n[prepare]\nphi_initial = 0.35\n"
                           "[run]\nsteps = 10\nseed = 3\n";
  const Scene r = parse_scene(text, {}, "t", ScenePurpose::run);
  const Scene p = parse_scene(text, {}, "t", ScenePurpose::prepare);
  CHECK(r.lx == p.lx);
  CHECK(r.ly == p.ly);
  CHECK(r.disk_area() / (r.lx * r.ly) == Approx(0.35).epsilon(1e-12));
  CHECK(r.placement == "random");
  CHECK(r.from.empty());
  CHECK(r.prepare.phi_initial == 0.35);
  CHECK(r.prepare.dphi == p.prepare.dphi);
  CHECK(r.prepare.max_relax_steps == p.prepare.max_relax_steps);
  for (const char* section : {"system", "prepare", "contact"}) {
    CAPTURE(section);
    CHECK(*r.resolved[section].as_table() == *p.resolved[section].as_table());
  }
  CHECK(toml::at_path(r.resolved, "initial.placement").value<std::string>() == "random");
  // Without a [prepare] section its defaults are read and recorded all the same.
  const Scene d = parse_scene("[system]\nn = 64\nphi = 0.8\n[run]\nsteps = 10\nseed = 3\n", {});
  CHECK(resolved_number(d, "prepare.phi_initial") == 0.4);
  CHECK(d.disk_area() / (d.lx * d.ly) == Approx(0.4).epsilon(1e-12));
  // The rules of prepare hold: a periodic box, phi at least that of the initial box, a seed.
  CHECK_THAT(error_of(text, {"system.periodic=false"}),
             Contains("system.periodic = false") && Contains("periodic box"));
  CHECK_THAT(error_of(text, {"system.phi=0.3"}),
             Contains("system.phi = 0.3") && Contains("initial box"));
  CHECK_THAT(error_of(text, SceneEdits{}.unset("run.seed")), Contains("run.seed = (missing)"));
  // A run without system.phi still needs a box.
  CHECK_THAT(error_of(text, SceneEdits{}.unset("system.phi")),
             Contains("system.box = (missing)") && Contains("system.phi"));
}

// Reference: README "Scene keys" for agitation.Gamma_from, run.checkpoint_every and
// run.equilibrate (parsing and validation; the run layer uses them).
TEST_CASE("scene: agitation.Gamma_from - run.checkpoint_every - run.equilibrate", "[scene]") {
  Text t;
  t.agitation = "Gamma_from = \"calibrated.h5\"\n";
  t.run += "seed = 1\n";
  const Scene s = parse_scene(t.str(), {});
  REQUIRE(s.agitation);
  CHECK(s.agitation->Gamma_from == "calibrated.h5");
  CHECK(std::isnan(s.agitation->Gamma));
  CHECK_FALSE(s.agitation->calibration);
  CHECK(s.checkpoint_every == 0);
  CHECK(s.equilibrate == 0);
  CHECK(resolved_number(s, "run.checkpoint_every") == 0);
  CHECK(resolved_number(s, "run.equilibrate") == 0);

  CHECK_THAT(error_of(t, {"agitation.Gamma=2"}),
             Contains("agitation.Gamma_from = \"calibrated.h5\"") && Contains("exactly one") &&
                 Contains("agitation.Gamma = 2") && Contains("--unset"));
  CHECK_THAT(error_of(t, {"agitation.temperature=1.5"}), Contains("agitation.temperature = 1.5") &&
                                                             Contains("exactly one") &&
                                                             Contains("agitation.Gamma_from"));
  CHECK_THAT(error_of(t, {"agitation.calibration_block=100"}),
             Contains("agitation.calibration_block") &&
                 Contains("only with agitation.temperature"));
  CHECK_THAT(error_of(t, {"agitation.Gamma_from=\"\""}),
             Contains("agitation.Gamma_from") && Contains("run file"));
  CHECK_THAT(error_of(t, {"agitation.Gamma_from=3"}),
             Contains("agitation.Gamma_from = 3") && Contains("must be a string"));

  const Scene r = parse_scene(Text{}.str(), {"run.checkpoint_every=1000", "run.equilibrate=2e4"});
  CHECK(r.checkpoint_every == 1000);
  CHECK(r.equilibrate == 20000);
  CHECK_THAT(error_of(Text{}, {"run.checkpoint_every=-1"}),
             Contains("run.checkpoint_every = -1") && Contains(">= 0"));
  CHECK_THAT(error_of(Text{}, {"run.equilibrate=-5"}),
             Contains("run.equilibrate = -5") && Contains(">= 0"));
  CHECK_THAT(error_of(Text{}, {"run.equilibrate=0.5"}),
             Contains("run.equilibrate") && Contains("must be an integer"));
}

// Reference: src/scene/reader.hpp: each key is declared once, with a default and a description,
// in a section of the scene; the unknown-key check accepts exactly the declared keys, and
// `granudiff keys` (describe_scene_keys) lists every one, conditional keys included.
TEST_CASE("scene: every key is declared once and listed by granudiff keys", "[scene]") {
  const auto keys = scene_keys();
  REQUIRE(keys.size() >= 50);
  const std::string listing = describe_scene_keys();
  std::vector<std::string> seen;
  for (const KeyInfo& k : declared_keys()) {
    CAPTURE(k.name);
    CHECK(std::count(keys.begin(), keys.end(), k.name) == 1);
    CHECK(std::find(seen.begin(), seen.end(), k.name) == seen.end()); // declared once
    seen.push_back(k.name);
    CHECK_FALSE(k.description.empty());
    CHECK_FALSE(k.default_text.empty());
    const auto& sections = scene_sections();
    CHECK(std::any_of(sections.begin(), sections.end(),
                      [&](const auto& s) { return s.first == k.section(); }));
    // Listed under its section heading.
    const auto heading = listing.find("\n[" + k.section() + "]");
    const auto next = listing.find("\n[", heading + 1);
    REQUIRE(heading != std::string::npos);
    const auto at = listing.find("\n  " + k.key() + " ", heading);
    CHECK(at != std::string::npos);
    CHECK(at < next);
    // Known to the unknown-key check (a bad value may be refused, but not as unknown).
    CHECK_THAT(error_of(Text{}, {k.name + "=\"?\""}), !Contains("unknown key"));
  }
  for (const std::string conditional :
       {"agitation.calibration_block", "agitation.Gamma_max", "agitation.Gamma_from",
        "integrator.rtol", "prepare.max_relax_steps", "jam.phi_max", "run.checkpoint_every",
        "run.equilibrate"}) {
    CAPTURE(conditional);
    CHECK(std::count(keys.begin(), keys.end(), conditional) == 1);
  }
  // Defaults as one writes them: the line of a key shows its default after the name.
  auto line_of = [&](const std::string& key) {
    const auto at = listing.find("\n  " + key + " ");
    return at == std::string::npos ? std::string()
                                   : listing.substr(at + 1, listing.find('\n', at + 1) - at - 1);
  };
  CHECK_THAT(line_of("calibration_block"), Contains(" 2000 "));
  CHECK_THAT(line_of("dt"), Contains(" 5e-4 "));
  CHECK_THAT(line_of("kn"), Contains(" 2e5 "));
}
