// Choosing a stepper: integrator.stepper selects the scheme and nothing else; unknown names are
// clear errors; without agitation, BAOAB and G-JF are velocity Verlet.
#include "integrators/stepper.hpp"
#include "src/core/errors.hpp"
#include "src/run/run_scene.hpp"
#include "src/scene/scene.hpp"
#include "tests/problems/steppers.hpp"
#include "tests/problems/two_disk.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

using namespace granudiff;
using namespace granudiff::test;

namespace {

// An agitated frictional packing small enough to run in a blink: 60 disks at area fraction 0.48.
const char* const kAgitatedScene = R"(
[system]
n = 60
box = [12.0, 12.0]
[contact]
kn = 2e5
kt = 2e5
mu = 0.1
gamma_n = 5.0
[agitation]
gamma = 1.0
Gamma = 6.0
[initial]
placement = "random"
[integrator]
dt = 2e-4
[run]
steps = 0
seed = 5
)";

toml::table without_stepper(const Scene& s) {
  toml::table t = s.resolved;
  t["integrator"].as_table()->erase("stepper");
  return t;
}

} // namespace

TEST_CASE("Switching integrator.stepper changes no other input: same resolved scene and model and "
          "initial state and kicks (reference: the verlet scene - exact equality)",
          "[stepper]") {
  const Scene base = parse_scene(kAgitatedScene, {"integrator.stepper=verlet"});
  Simulation reference = build_simulation(base);
  for (const auto& name : steppers_under_test()) {
    INFO("stepper " << name);
    const Scene scene = parse_scene(kAgitatedScene, {"integrator.stepper=" + name});
    CHECK(stepper_name(scene.integrator.stepper) == name);
    CHECK(scene.resolved["integrator"]["stepper"].value<std::string>() == name);
    CHECK(without_stepper(scene) == without_stepper(base));
    CHECK(scene.integrator.dt == base.integrator.dt);
    Simulation sim = build_simulation(scene);
    CHECK(sim.stepper->name() == name);
    CHECK((sim.state.position == reference.state.position).all());
    CHECK((sim.state.velocity == reference.state.velocity).all());
    CHECK((sim.state.omega == reference.state.omega).all());
    REQUIRE(sim.model->agitation());
    const Agitation& a = *sim.model->agitation();
    const Agitation& r = *reference.model->agitation();
    CHECK(a.gamma == r.gamma);
    CHECK(a.Gamma == r.Gamma);
    CHECK(a.seed == r.seed);
    CHECK(a.unit_kick(17, 3) == r.unit_kick(17, 3));
    CHECK((sim.model->particles().radius == reference.model->particles().radius).all());
    // It runs: 2000 steps of the agitated frictional packing, with contacts, stay finite with
    // overlaps below 5% of R_i + R_j; time and step agree.
    Forces probe;
    int contacts = 0;
    double overlap = 0;
    for (int k = 0; k < 2000; ++k) {
      sim.stepper->step(sim.state, *sim.model);
      sim.model->evaluate(sim.state, 0.0, probe);
      contacts += probe.contacts;
      overlap = std::max(overlap, probe.max_overlap);
    }
    CHECK(contacts > 0);
    CHECK(overlap < 0.05);
    CHECK(sim.state.step == 2000);
    CHECK(sim.state.time == Approx(2000 * base.integrator.dt).epsilon(1e-12));
    CHECK(sim.state.position.allFinite());
    CHECK(sim.state.velocity.allFinite());
    CHECK(sim.stepper->force_evaluations() >= 2000);
  }
}

TEST_CASE("An unknown stepper name is an InputError naming integrator.stepper and the value and "
          "listing every valid stepper",
          "[stepper]") {
  try {
    parse_scene(kAgitatedScene, {"integrator.stepper=rk4"});
    FAIL("rk4 was accepted");
  } catch (const InputError& e) {
    const std::string what = e.what();
    INFO(what);
    CHECK(what.find("integrator.stepper") != std::string::npos);
    CHECK(what.find("\"rk4\"") != std::string::npos);
    for (const auto& name : stepper_names())
      CHECK(what.find(name) != std::string::npos);
  }
  CHECK_THROWS_AS(stepper_kind("Heun"), InputError); // names are case-sensitive
  StepperOptions o;
  for (const auto& name : stepper_names()) {
    o.stepper = stepper_kind(name);
    CHECK(make_stepper(o)->name() == name);
  }
}

TEST_CASE("Without agitation baoab and gjf are velocity Verlet bit for bit (damped frictional "
          "oblique collision with the Coulomb cap active - reference: stepper verlet - exact "
          "equality)",
          "[stepper]") {
  TwoDisk p;
  p.gamma_n = 5.0;
  p.v0 = {1.0, 0.5};
  p.v1 = {-1.0, 0.0};
  p.w0 = 3.0;
  p.x1 = {10.3, 10.2};
  p.dt = 2e-6;
  auto run = [&](const std::string& name) {
    p.stepper = name;
    Simulation sim = build_simulation(p.scene());
    const Collision c = collide(sim, 100000);
    REQUIRE(c.separated);
    return sim;
  };
  const Simulation verlet = run("verlet");
  for (const char* name : {"baoab", "gjf"}) {
    INFO("stepper " << name);
    const Simulation sim = run(name);
    CHECK(sim.state.step == verlet.state.step);
    CHECK((sim.state.position == verlet.state.position).all());
    CHECK((sim.state.velocity == verlet.state.velocity).all());
    CHECK((sim.state.omega == verlet.state.omega).all());
    CHECK(sim.stepper->force_evaluations() == verlet.stepper->force_evaluations());
  }
}
