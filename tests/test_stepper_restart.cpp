// Restarts: a run interrupted between two steps (State copied, Model::save, Stepper::save into
// Archives, model and stepper destroyed, new ones built by make_model / make_stepper from the
// same scene, State restored, Model::load, Stepper::load) goes on bit for bit as the run that was
// never interrupted (integrators/stepper.hpp, "save / load").
//
// Reference: the uninterrupted run of the same scene. Tolerance: none, exact equality (==) of
// positions, velocities, spins, pair list, histories, time, step, neighbour builds,
// force_evaluations(), counters() and the located events (take_events(), both halves joined).
// Rows: every registered stepper (stepper_names(), so a new stepper is covered the moment it is
// registered), plus arkode with strang splitting and arkode adaptive. Adaptive arkode is held
// to exact equality where the uninterrupted run resets ARKODE at the next step anyway, and
// elsewhere (its error controller's history is not restored) to the tolerances of
// check_close() (integrators/arkode/arkode_erk.hpp, "save / load").
// Scenes: an agitated frictional damped periodic packing of 160 disks (contacts, neighbour-list
// rebuilds, histories, the Coulomb cap), interrupted at half the run and right after a step that
// rebuilt the list; and an oblique damped sliding two-disk collision (arkode: root finding at
// onset, clamp and release), interrupted at onset, in mid-contact and at release.
#include "integrators/stepper.hpp"
#include "models/make_model.hpp"
#include "src/core/archive.hpp"
#include "src/run/run_scene.hpp"
#include "src/scene/scene.hpp"
#include "tests/problems/steppers.hpp"
#include "tests/problems/two_disk.hpp"

#include "tests/problems/kicked_packing.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

using namespace granudiff;
using namespace granudiff::test;

namespace {

struct Row {
  std::string label;
  StepperOptions options; // dt is the scene's
  // Adaptive ARKODE resumes bit for bit only where the uninterrupted run resets ARKODE at the
  // next step anyway (integrators/arkode/arkode_erk.hpp, "save / load"): after a kick, unless a
  // list rebuild changed the history length (then it resizes ARKODE, which keeps the error
  // controller's history); never in a deterministic run. Elsewhere the test asserts agreement
  // to the tolerances instead.
  bool controller_history = false;
};

std::vector<Row> rows() {
  std::vector<Row> out;
  for (const auto& name : steppers_under_test()) {
    StepperOptions o;
    o.stepper = stepper_kind(name);
    out.push_back({name, o});
  }
  StepperOptions strang;
  strang.stepper = StepperKind::arkode;
  strang.splitting = Splitting::strang;
  out.push_back({"arkode strang", strang});
  StepperOptions adaptive;
  adaptive.stepper = StepperKind::arkode;
  adaptive.adaptive = true;
  out.push_back({"arkode adaptive", adaptive, true});
  return out;
}

Scene with_stepper(Scene scene, const Row& row) {
  const double dt = scene.integrator.dt;
  scene.integrator = row.options;
  scene.integrator.dt = dt;
  return scene;
}

struct Run {
  State state;
  long evaluations = 0, builds = 0;
  std::map<std::string, double> counters;
  std::vector<ContactEvent> events;
};

Run finish(const State& s, const Model& model, Stepper& stepper, std::vector<ContactEvent> ev) {
  Run r;
  r.state = s;
  r.evaluations = stepper.force_evaluations();
  r.builds = model.neighbour_builds();
  r.counters = stepper.counters();
  for (const auto& e : stepper.take_events())
    ev.push_back(e);
  r.events = std::move(ev);
  return r;
}

Run straight(const Scene& scene, long steps) {
  Simulation sim = build_simulation(scene);
  for (long k = 0; k < steps; ++k)
    sim.stepper->step(sim.state, *sim.model);
  return finish(sim.state, *sim.model, *sim.stepper, {});
}

// `first` steps, save, destroy, rebuild, load, then steps - first more. The events located so
// far are taken before the save (as an observer does), or left to the checkpoint.
Run resumed(const Scene& scene, long steps, long first, bool take_before_save = true) {
  State saved;
  Archive model_archive, stepper_archive;
  std::vector<ContactEvent> events;
  {
    Simulation sim = build_simulation(scene);
    for (long k = 0; k < first; ++k)
      sim.stepper->step(sim.state, *sim.model);
    saved = sim.state;
    if (take_before_save) events = sim.stepper->take_events();
    sim.model->save(model_archive);
    sim.stepper->save(stepper_archive);
  } // model and stepper destroyed
  std::unique_ptr<Model> model =
      make_model(scene.model_params(), Box{scene.lx, scene.ly, scene.periodic});
  std::unique_ptr<Stepper> stepper = make_stepper(scene.integrator);
  State state = saved;
  model->load(model_archive);
  stepper->load(stepper_archive);
  for (long k = first; k < steps; ++k)
    stepper->step(state, *model);
  return finish(state, *model, *stepper, std::move(events));
}

bool same_pairs(const std::vector<Pair>& a, const std::vector<Pair>& b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](Pair p, Pair q) {
           return p.i == q.i && p.j == q.j;
         });
}

bool same_events(const std::vector<ContactEvent>& a, const std::vector<ContactEvent>& b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(),
                                            [](const ContactEvent& p, const ContactEvent& q) {
                                              return p.kind == q.kind && p.time == q.time &&
                                                     p.i == q.i && p.j == q.j;
                                            });
}

void check_identical(const Run& a, const Run& b) {
  CHECK(a.state.step == b.state.step);
  CHECK(a.state.time == b.state.time);
  CHECK((a.state.position == b.state.position).all());
  CHECK((a.state.velocity == b.state.velocity).all());
  CHECK((a.state.omega == b.state.omega).all());
  CHECK(same_pairs(a.state.pairs, b.state.pairs));
  CHECK(a.state.history == b.state.history);
  CHECK(a.builds == b.builds);
  CHECK(a.evaluations == b.evaluations);
  CHECK(a.counters == b.counters);
  CHECK(same_events(a.events, b.events));
  if (a.counters != b.counters)
    for (const auto& [key, value] : a.counters)
      WARN(key << ": uninterrupted " << value << ", resumed "
               << (b.counters.count(key) ? b.counters.at(key) : NAN));
}

// Where adaptive ARKODE's controller history makes the restarted run differ (other internal
// step sizes): the same step and time, the same pair list, positions within tol_x, velocities
// and spins within tol_v (absolute), event times within 1e-10. The two runs differ by the local
// errors the controller admits (rtol = 1e-8, atol = 1e-10 per internal step); the tolerances are
// per scene, below.
void check_close(const Run& a, const Run& b, double tol_x, double tol_v) {
  CHECK(a.state.step == b.state.step);
  CHECK(a.state.time == b.state.time);
  CHECK(same_pairs(a.state.pairs, b.state.pairs));
  const double dx = (a.state.position - b.state.position).abs().maxCoeff();
  const double dv = (a.state.velocity - b.state.velocity).abs().maxCoeff();
  const double dw = (a.state.omega - b.state.omega).abs().maxCoeff();
  CAPTURE(dx, dv, dw);
  CHECK(dx <= tol_x);
  CHECK(dv <= tol_v);
  CHECK(dw <= tol_v);
  REQUIRE(a.events.size() == b.events.size());
  for (std::size_t k = 0; k < a.events.size(); ++k) {
    CHECK(a.events[k].kind == b.events[k].kind);
    CHECK(std::abs(a.events[k].time - b.events[k].time) <= 1e-10);
  }
}

struct Rebuild {
  long step;    // the step at whose end the list was rebuilt
  bool resized; // and the history length changed
};
// The rebuilds of the uninterrupted run.
std::vector<Rebuild> rebuilds(const Scene& scene, long steps) {
  Simulation sim = build_simulation(scene);
  std::vector<Rebuild> out;
  for (long k = 0; k < steps; ++k) {
    const long before = sim.model->neighbour_builds();
    const std::size_t length = sim.state.history.size();
    sim.stepper->step(sim.state, *sim.model);
    if (sim.model->neighbour_builds() != before)
      out.push_back({k + 1, sim.state.history.size() != length});
  }
  return out;
}

} // namespace

TEST_CASE("A restarted run is bit for bit the uninterrupted one: agitated frictional packing of "
          "160 disks with list rebuilds, every stepper (reference: the uninterrupted run - exact "
          "equality - adaptive arkode after a resize within 1e-8 in x and 1e-5 in v one step "
          "later)",
          "[stepper][restart]") {
  constexpr long kSteps = 400;
  const Scene packing = parse_scene(kKickedPacking, {});
  for (const Row& row : rows()) {
    const Scene scene = with_stepper(packing, row);
    const Run ref = straight(scene, kSteps);
    // The scene exercises what a restart must carry: contacts with histories, rebuilds.
    const auto rebuilt = rebuilds(scene, kSteps);
    const long histories = std::count_if(ref.state.history.begin(), ref.state.history.end(),
                                         [](double s) { return s != 0; });
    INFO(row.label << ": " << rebuilt.size() << " rebuilds, " << histories
                   << " nonzero histories at the end");
    REQUIRE(rebuilt.size() >= 3);
    REQUIRE(histories >= 5);
    // Right after a step whose end rebuilt the list and changed the history length (past the
    // first quarter), and at half (no rebuild there).
    const auto after = std::find_if(rebuilt.begin(), rebuilt.end(), [](const Rebuild& r) {
      return r.step > kSteps / 4 && r.resized;
    });
    REQUIRE(after != rebuilt.end());
    REQUIRE(std::none_of(rebuilt.begin(), rebuilt.end(),
                         [](const Rebuild& r) { return r.step == kSteps / 2; }));
    for (const long first : {kSteps / 2, after->step}) {
      INFO(row.label << ", interrupted after step " << first);
      // Adaptive ARKODE resized there: one step later the runs must agree within 1e-8 in x and
      // 1e-5 in v and w (|v| up to 5; about 17 internal steps per macro step, and un-located
      // damped contact onsets, where the error control admits more than rtol; measured 2e-10,
      // 5e-7 and 2e-6). After more steps the packing's chaos amplifies the difference.
      if (row.controller_history && first == after->step)
        check_close(straight(scene, first + 1), resumed(scene, first + 1, first), 1e-8, 1e-5);
      else
        check_identical(ref, resumed(scene, kSteps, first));
    }
  }
}

TEST_CASE("A restarted run is bit for bit the uninterrupted one: damped sliding two-disk "
          "collision interrupted at onset, in mid-contact and at release, every stepper "
          "(reference: the uninterrupted run - exact equality - adaptive arkode within 1e-9 in x "
          "and 1e-7 in v)",
          "[stepper][restart][two-disk]") {
  TwoDisk p;
  p.gamma_n = 5.0;
  p.v0 = {1.0, 0.5};
  p.v1 = {-1.0, 0.0};
  p.w0 = 3.0;
  p.x1 = {10.3, 10.2};
  p.dt = 2e-4;
  const Scene collision = p.scene();
  for (const Row& row : rows()) {
    const Scene scene = with_stepper(collision, row);
    // Where the contact is: steps whose end state touches.
    Simulation probe = build_simulation(scene);
    long onset = -1, release = -1;
    for (long k = 1; k <= 2000 && release < 0; ++k) {
      probe.stepper->step(probe.state, *probe.model);
      const bool touching = gap(probe) < 0;
      if (touching && onset < 0) onset = k;
      if (!touching && onset >= 0) release = k;
    }
    INFO(row.label << ": contact over steps " << onset << " .. " << release);
    REQUIRE(onset > 10);
    REQUIRE(release > onset + 20);
    const long steps = release + 50;
    const Run ref = straight(scene, steps);
    REQUIRE(ref.state.history.size() == 1);
    const long mid = (onset + release) / 2;
    for (const long first : {onset, mid, release}) {
      // In mid-contact the events found so far are left in the checkpoint (not taken before).
      INFO(row.label << ", interrupted after step " << first);
      const Run run = resumed(scene, steps, first, first != mid);
      // Deterministic adaptive ARKODE (no reset between macro steps): within 1e-9 in x and
      // 1e-7 in v and w at the end, 50 steps after release (measured 1e-10, 3e-9, 1.3e-8).
      if (row.controller_history)
        check_close(ref, run, 1e-9, 1e-7);
      else
        check_identical(ref, run);
    }
  }
}
