// Stepper::end_forces(): the contact forces of each stepper's last evaluation at the positions
// it returned, for observers (virial, contact count).
//
// References and tolerances:
//  - contacts: a fresh pure evaluation Model::evaluate(state, 0) at the returned state, exact
//    equality of the contact count and the largest overlap (both depend on positions only);
//  - the elastic part: with gamma_n = 0 the contact forces depend on positions and histories
//    only, not on the velocities each stepper's evaluation used (its header says which), so
//    forces, torques and virial agree with the fresh evaluation within 1e-12 relative to the
//    largest (the fresh one projects the committed history on the cap once more, which may move
//    it by a rounding error);
//  - trajectory: a run calling end_forces() after every step equals one that never calls it,
//    bit for bit (==): state, force_evaluations(), counters().
// Every registered stepper (stepper_names()), plus arkode with strang splitting; an agitated
// frictional periodic packing of 160 disks at phi = 0.6 (contacts, rebuilds, the cap).
#include "integrators/stepper.hpp"
#include "src/run/run_scene.hpp"
#include "src/scene/scene.hpp"
#include "tests/problems/steppers.hpp"

#include "tests/problems/kicked_packing.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

using namespace granudiff;
using namespace granudiff::test;

namespace {

std::vector<std::vector<std::string>> stepper_rows() {
  std::vector<std::vector<std::string>> out;
  for (const auto& name : steppers_under_test())
    out.push_back({"integrator.stepper=" + name});
  out.push_back({"integrator.stepper=arkode", "integrator.splitting=strang"});
  return out;
}

std::string label(const std::vector<std::string>& overrides) {
  std::string out;
  for (const auto& o : overrides)
    out += (out.empty() ? "" : " ") + o;
  return out;
}

double max_abs(const Eigen::ArrayXXd& a) {
  return a.size() ? a.abs().maxCoeff() : 0.0;
}

} // namespace

TEST_CASE("end_forces: the contacts of a fresh evaluation at the returned state, every stepper "
          "(reference: Model::evaluate(state, 0) - exact contact count and overlap - forces "
          "within 1e-12 relative without normal damping)",
          "[stepper][end_forces]") {
  constexpr int kSteps = 200;
  for (const auto& overrides : stepper_rows()) {
    for (const double gamma_n : {5.0, 0.0}) {
      std::vector<std::string> o = overrides;
      o.push_back("contact.gamma_n=" + std::to_string(gamma_n));
      INFO(label(o));
      Simulation sim = build_simulation(parse_scene(kKickedPacking, o));
      Forces fresh;
      long contacts = 0, mismatched = 0, force_off = 0;
      double worst = 0;
      for (int k = 0; k <= kSteps; ++k) {
        if (k > 0) sim.stepper->step(sim.state, *sim.model); // k = 0: before the first step
        const Forces& end = sim.stepper->end_forces(sim.state, *sim.model);
        sim.model->evaluate(sim.state, 0.0, fresh);
        contacts += fresh.contacts;
        if (end.contacts != fresh.contacts || end.max_overlap != fresh.max_overlap) ++mismatched;
        if (gamma_n == 0) {
          const double scale = std::max(max_abs(fresh.force), 1e-300);
          const double off = std::max(
              {max_abs(end.force - fresh.force) / scale, max_abs(end.torque - fresh.torque) / scale,
               std::abs(end.virial - fresh.virial) / std::max(std::abs(fresh.virial), 1e-300)});
          worst = std::max(worst, off);
          if (off > 1e-12) ++force_off;
        }
      }
      CAPTURE(contacts, mismatched, force_off, worst);
      CHECK(contacts > kSteps); // contacts at most steps
      CHECK(mismatched == 0);
      CHECK(force_off == 0);
    }
  }
}

TEST_CASE("end_forces does not change the trajectory: a run calling it after every step equals "
          "one that never does, every stepper (exact equality)",
          "[stepper][end_forces]") {
  constexpr int kSteps = 200;
  for (const auto& overrides : stepper_rows()) {
    INFO(label(overrides));
    const Scene scene = parse_scene(kKickedPacking, overrides);
    Simulation quiet = build_simulation(scene), asked = build_simulation(scene);
    double virial = 0;
    for (int k = 0; k < kSteps; ++k) {
      quiet.stepper->step(quiet.state, *quiet.model);
      asked.stepper->step(asked.state, *asked.model);
      virial += asked.stepper->end_forces(asked.state, *asked.model).virial;
      virial += asked.stepper->end_forces(asked.state, *asked.model).virial; // twice: no harm
    }
    CHECK(virial > 0);
    CHECK((quiet.state.position == asked.state.position).all());
    CHECK((quiet.state.velocity == asked.state.velocity).all());
    CHECK((quiet.state.omega == asked.state.omega).all());
    CHECK(quiet.state.history == asked.state.history);
    CHECK(quiet.state.time == asked.state.time);
    CHECK(quiet.stepper->force_evaluations() == asked.stepper->force_evaluations());
    CHECK(quiet.stepper->counters() == asked.stepper->counters());
  }
}
