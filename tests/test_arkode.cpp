// The ARKODE stepper's own behaviour: contact events (onset, release) from root finding, the
// Coulomb cap as a post-step projection, history erasure, counters (also as HDF5 attributes),
// the cost per step, table validation, and the lie / strang kick splitting.
#include "integrators/arkode/arkode_erk.hpp"
#include "src/core/errors.hpp"
#include "src/io/output_file.hpp"
#include "tests/problems/two_disk.hpp"

#include <catch2/catch.hpp>
#include <gsl/gsl_sf_gamma.h>
#include <hdf5.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {

using granudiff::Scene;
using granudiff::Simulation;
using granudiff::test::TwoDisk;

constexpr double kKn = 2e5, kMeff = 0.5;

double delta_max(double v0) {
  return std::pow(5 * kMeff * v0 * v0 / (4 * kKn), 0.4);
}
double contact_time(double v0) {
  return 2 * 0.4 * gsl_sf_beta(0.4, 0.5) * delta_max(v0) / v0;
}

// The contact record an observer makes of the stepper's events (/collision): t_start = first
// onset, t_end = first release after it, count = number of onsets.
struct CollisionRecord {
  double t_start = NAN, t_end = NAN;
  int count = 0;
};
CollisionRecord record(const std::vector<granudiff::ContactEvent>& events) {
  CollisionRecord r;
  for (const auto& e : events) {
    if (e.kind == granudiff::ContactEvent::onset) {
      if (r.count++ == 0) r.t_start = e.time;
    } else if (r.count > 0 && std::isnan(r.t_end)) {
      r.t_end = e.time;
    }
  }
  return r;
}

// Head-on: disk 0 at x = 9, disk 1 a gap g0 beyond contact, closing at v0.
TwoDisk head_on(double v0, double g0, double dt, double gamma_n = 0) {
  TwoDisk p;
  p.kn = kKn;
  p.mu = 0;
  p.gamma_n = gamma_n;
  p.stepper = "arkode";
  p.dt = dt;
  p.x1 = {9.0 + p.r_small + p.r_large + g0, 10.0};
  p.v0 = {0.5 * v0, 0.0};
  p.v1 = {-0.5 * v0, 0.0};
  return p;
}

void set_adaptive(Scene& s, double rtol, double atol) {
  s.integrator.adaptive = true;
  s.integrator.rtol = rtol;
  s.integrator.atol = atol;
}

// Stages of each table: one right-hand side each per step (first same as last is off).
const std::map<std::string, int> kStages = {{"heun-euler", 2},
                                            {"bogacki-shampine", 4},
                                            {"dormand-prince", 7},
                                            {"verner", 8},
                                            {"fehlberg", 13}};

} // namespace

// Reference: free flight for the onset, g0 / v0 (within 1e-12: the root is refined by Newton
// steps on the gap, exact in free flight), and the Hertz contact time
// t_c = 2 (2/5) B(2/5, 1/2) delta_max / v0, delta_max = (5 m_eff v0^2 / (4 Kn))^{2/5}, for the
// root-found release minus onset (within 1e-6 relative), fixed step t_c / 40 and adaptive.
TEST_CASE("contact onset and end from root finding: free flight and the Hertz contact time "
          "(1e-12 absolute, 1e-6 relative)",
          "[arkode][roots]") {
  const double v0 = 2.0, g0 = 0.0123, tc = contact_time(v0);
  for (const bool adaptive : {false, true}) {
    DYNAMIC_SECTION((adaptive ? "adaptive rtol 1e-10" : "fixed step t_c / 40")) {
      Scene scene = head_on(v0, g0, adaptive ? tc / 4 : tc / 40).scene();
      if (adaptive) set_adaptive(scene, 1e-10, 1e-13);
      Simulation sim = granudiff::build_simulation(scene);
      const granudiff::test::Collision c = granudiff::test::collide(sim, 1000);
      REQUIRE(c.separated);
      const auto events = sim.stepper->take_events();
      REQUIRE(events.size() == 2);
      CHECK(events[0].kind == granudiff::ContactEvent::onset);
      CHECK(events[1].kind == granudiff::ContactEvent::release);
      for (const auto& e : events)
        CHECK((e.i == 0 && e.j == 1));
      const double t_start = events[0].time, t_end = events[1].time;
      CAPTURE(t_start - g0 / v0, (t_end - t_start) / tc - 1);
      CHECK(std::abs(t_start - g0 / v0) < 1e-12);
      CHECK(std::abs((t_end - t_start) / tc - 1) < 1e-6);
      CHECK(sim.stepper->take_events().empty()); // taken: gone
      auto k = sim.stepper->counters();
      CHECK(k.count("collision/t_start") == 0); // events, not counters
      CHECK(k["integrator/root_returns"] >= 2);
    }
  }
}

// Reference: the cap |F_t| <= mu F_n with F_n = max(0, Kn delta^{3/2} - gamma_n v_n) computed
// here from the state (not by the model), relative slack 1e-12, after every macro step of a
// damped sliding impact (mu = 0.1, relative tangential velocity 1), fixed step and adaptive;
// the history is exactly 0 whenever the disks do not touch, so also after separation. The
// impact must slide (on the cap at 90% of the touching steps) and reach the clamp (F_n = 0
// while touching, where the cap is 0 and so is the history).
TEST_CASE("Coulomb cap holds after every macro step and the history is 0 after separation",
          "[arkode][friction]") {
  const double v0 = 2.0, tc = contact_time(v0), gamma_n = 5, mu = 0.1;
  for (const bool adaptive : {false, true}) {
    DYNAMIC_SECTION((adaptive ? "adaptive" : "fixed step")) {
      TwoDisk p = head_on(v0, 0.0123, tc / 200, gamma_n);
      p.mu = mu;
      p.v0[1] = 0.5, p.v1[1] = -0.5;
      Scene scene = p.scene();
      if (adaptive) set_adaptive(scene, 1e-8, 1e-11);
      Simulation sim = granudiff::build_simulation(scene);
      long touching = 0, on_cap = 0, clamped = 0, violations = 0, stale = 0;
      bool separated_after_contact = false;
      const auto check = [&](const Simulation& s) {
        const auto& x = s.state.position;
        const auto& v = s.state.velocity;
        const double dx = x(0, 0) - x(0, 1), dy = x(1, 0) - x(1, 1), r = std::hypot(dx, dy);
        const double delta = p.r_small + p.r_large - r;
        const double hist = s.state.history.at(0);
        if (delta <= 0) {
          if (hist != 0.0) ++stale;
          if (touching > 0) separated_after_contact = true;
          return;
        }
        ++touching;
        const double vn = ((v(0, 0) - v(0, 1)) * dx + (v(1, 0) - v(1, 1)) * dy) / r;
        const double fn = std::max(0.0, kKn * delta * std::sqrt(delta) - gamma_n * vn);
        const double ft = p.kt * std::sqrt(delta) * std::abs(hist);
        if (ft > mu * fn * (1 + 1e-12) + 1e-300) ++violations;
        if (ft >= mu * fn * (1 - 1e-9) && fn > 0) ++on_cap;
        if (fn == 0) ++clamped;
      };
      const granudiff::test::Collision c = granudiff::test::collide(sim, 10000, check);
      REQUIRE(c.separated);
      for (int k = 0; k < 20; ++k) { // well after separation
        sim.stepper->step(sim.state, *sim.model);
        check(sim);
      }
      CAPTURE(touching, on_cap, clamped, violations, stale);
      CHECK(touching > 150);
      CHECK(violations == 0);
      CHECK(stale == 0);
      CHECK(separated_after_contact);
      CHECK(on_cap > touching * 9 / 10);
      CHECK(clamped > 0);
      CHECK(sim.state.history.at(0) == 0.0);
    }
  }
}

// Reference: exact bookkeeping. The counters exist and agree (force evaluations = ARKODE's
// right-hand-side evaluations + projections; no error-test failures with a fixed step; at least
// one ARKODE step per macro step); the contact events are one onset and one release; the CLI
// path (OutputFile::write_counters) stores the counters and the collision record made from the
// events as attributes of /integrator and /collision with the same values.
TEST_CASE("counters: ARKODE's statistics and the contact events, also as HDF5 attributes",
          "[arkode][counters]") {
  const double v0 = 2.0, tc = contact_time(v0);
  TwoDisk p = head_on(v0, 0.0123, tc / 50, 5.0);
  p.mu = 0.1;
  Simulation sim = granudiff::build_simulation(p.scene());
  const granudiff::test::Collision c = granudiff::test::collide(sim, 1000);
  REQUIRE(c.separated);
  auto k = sim.stepper->counters();
  for (const char* key :
       {"integrator/steps", "integrator/step_attempts", "integrator/rhs_evaluations",
        "integrator/error_test_failures", "integrator/projections", "integrator/resets",
        "integrator/root_returns"}) {
    CAPTURE(key);
    CHECK(k.count(key) == 1);
  }
  const CollisionRecord collision = record(sim.stepper->take_events());
  CHECK(collision.count == 1);
  REQUIRE(std::isfinite(collision.t_start));
  REQUIRE(std::isfinite(collision.t_end));
  CHECK(collision.t_end > collision.t_start);
  k["collision/t_start"] = collision.t_start;
  k["collision/t_end"] = collision.t_end;
  k["collision/count"] = collision.count;
  CHECK(k.at("integrator/rhs_evaluations") + k.at("integrator/projections") ==
        double(sim.stepper->force_evaluations()));
  CHECK(k.at("integrator/error_test_failures") == 0);
  CHECK(k.at("integrator/steps") >= double(c.steps));
  CHECK(k.at("integrator/steps") == k.at("integrator/step_attempts"));
  CHECK(k.at("integrator/projections") == k.at("integrator/steps")); // frictional: one each

  const std::string path = "test_arkode_counters.h5";
  {
    granudiff::OutputFile writer(path, "run");
    writer.write_counters(k);
    writer.finish();
  }
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(file >= 0);
  auto read = [&](const char* group, const char* name) {
    double value = NAN;
    const hid_t a = H5Aopen_by_name(file, group, name, H5P_DEFAULT, H5P_DEFAULT);
    if (a >= 0) {
      H5Aread(a, H5T_NATIVE_DOUBLE, &value);
      H5Aclose(a);
    }
    return value;
  };
  CHECK(read("/collision", "t_start") == k.at("collision/t_start"));
  CHECK(read("/collision", "t_end") == k.at("collision/t_end"));
  CHECK(read("/integrator", "steps") == k.at("integrator/steps"));
  CHECK(read("/integrator", "rhs_evaluations") == k.at("integrator/rhs_evaluations"));
  CHECK(read("/integrator", "error_test_failures") == 0);
  H5Fclose(file);
  std::remove(path.c_str());
}

// Reference: exact counts. Per macro step a fixed-step table costs its stage count s (the
// postprocess hook disables first-same-as-last, so f(t_{n+1}, y_{n+1}) is recomputed once and
// serves as the next step's first stage); each reset after a kick adds one evaluation (the
// end-of-step one is then wasted); a frictional scene adds one cap projection per step and one
// after each kick (lie: one kick per step).
TEST_CASE("cost per step: s evaluations, +1 with kicks, +1 projection with friction (+1 more "
          "with kicks)",
          "[arkode][cost]") {
  auto scene_text = [](const std::string& table, bool agitated, bool friction) {
    std::ostringstream t;
    t << "[system]\nn = 4\nbox = [40.0, 40.0]\n"
      << "[contact]\nmu = " << (friction ? 0.1 : 0.0) << "\ngamma_n = 0.0\n"
      << (agitated ? "[agitation]\ngamma = 1.0\nGamma = 0.01\n" : "")
      << "[initial]\nposition = [[5.0, 5.0], [6.25, 5.0], [20.0, 20.0], [30.0, 30.0]]\n"
      << "velocity = [[0.1, 0.0], [-0.1, 0.0], [0.1, 0.2], [0.0, -0.1]]\n"
      << "[integrator]\nstepper = \"arkode\"\ndt = 1e-4\ntable = \"" << table << "\"\n"
      << "[run]\nsteps = 0\nseed = 5\n";
    return t.str();
  };
  for (const auto& [table, stages] : kStages)
    for (const bool agitated : {false, true})
      for (const bool friction : {false, true}) {
        DYNAMIC_SECTION(table << (agitated ? ", kicks" : "") << (friction ? ", friction" : "")) {
          Simulation sim = granudiff::build_simulation(
              granudiff::parse_scene(scene_text(table, agitated, friction), {}));
          // Disks 0 and 1 (R = 0.5) overlap by 0.05: a touching pair with a history.
          sim.state.position(0, 1) -= 0.3;
          sim.stepper->step(sim.state, *sim.model); // start-up: one extra evaluation
          REQUIRE(sim.state.history.size() == (friction ? 1u : 0u));
          const long before = sim.stepper->force_evaluations();
          const long builds = sim.model->neighbour_builds();
          const int steps = 10;
          for (int k = 0; k < steps; ++k)
            sim.stepper->step(sim.state, *sim.model);
          REQUIRE(sim.model->neighbour_builds() == builds); // no rebuild in between
          const long per_step = (sim.stepper->force_evaluations() - before) / steps;
          CHECK((sim.stepper->force_evaluations() - before) % steps == 0);
          CHECK(per_step == stages + (agitated ? 1 : 0) + (friction ? (agitated ? 2 : 1) : 0));
        }
      }
}

// Reference: the message lists every valid table (an InputError, exit status 2 in the CLI).
TEST_CASE("an unknown integrator.table is an InputError listing the valid tables",
          "[arkode][input]") {
  const std::string base = "[system]\nn = 2\nbox = [10.0, 10.0]\nperiodic = false\n"
                           "[initial]\nposition = [[2.0, 5.0], [5.0, 5.0]]\n"
                           "[integrator]\nstepper = \"arkode\"\n[run]\nsteps = 1\n";
  for (const std::string stepper : {"arkode", "verlet"}) {
    CAPTURE(stepper);
    try {
      granudiff::parse_scene(base, {"integrator.table=rk4", "integrator.stepper=" + stepper});
      FAIL("no InputError");
    } catch (const granudiff::InputError& e) {
      const std::string what = e.what();
      CAPTURE(what);
      CHECK(what.find("integrator.table") != std::string::npos);
      CHECK(what.find("rk4") != std::string::npos);
      for (const auto& name : granudiff::arkode_table_names())
        CHECK(what.find("\"" + name + "\"") != std::string::npos);
    }
  }
  for (const auto& name : granudiff::arkode_table_names())
    CHECK_NOTHROW(granudiff::parse_scene(base, {"integrator.table=" + name}));
}

// Reference: the exact one-step maps of the two splittings on free disks (no contacts), with
// the ERK flow of v' = -gamma v, x' = v equal to the exact exponential to 1e-12 at gamma dt =
// 0.02 (dormand-prince's local error there is ~1e-13 relative):
//   lie:    v1 = e v0 + s R,                x1 = x0 + (1 - e) / gamma v0
//   strang: v1 = e (v0 + s R / 2) + s R / 2, x1 = x0 + (1 - e) / gamma (v0 + s R / 2)
// with e = exp(-gamma dt), s = sqrt(Gamma dt) / m and R the step's unit kick.
TEST_CASE("lie and strang kicks: exact one-step maps on free disks (1e-12)", "[arkode][kicks]") {
  for (const std::string splitting : {"lie", "strang"})
    for (const std::string noise : {"uniform", "gaussian"}) {
      DYNAMIC_SECTION(splitting << ", " << noise) {
        std::ostringstream t;
        t << "[system]\nn = 4\nbox = [100.0, 100.0]\n[contact]\nmu = 0.0\ngamma_n = 0.0\n"
          << "[agitation]\ngamma = 2.0\nGamma = 0.5\nnoise = \"" << noise << "\"\n"
          << "[initial]\nposition = [[10.0, 10.0], [60.0, 10.0], [10.0, 60.0], [60.0, 60.0]]\n"
          << "velocity = [[0.3, -0.2], [0.0, 0.5], [-0.7, 0.1], [0.2, 0.2]]\n"
          << "[integrator]\nstepper = \"arkode\"\ndt = 0.01\nsplitting = \"" << splitting
          << "\"\n[run]\nsteps = 0\nseed = 11\n";
        Simulation sim = granudiff::build_simulation(granudiff::parse_scene(t.str(), {}));
        const auto& a = *sim.model->agitation();
        const double dt = 0.01, e = std::exp(-a.gamma * dt);
        const double s = std::sqrt(a.Gamma * dt) * sim.model->particles().inv_mass[0];
        for (int step = 0; step < 3; ++step) {
          const Eigen::Array2Xd x0 = sim.state.position, v0 = sim.state.velocity;
          const std::int64_t n = sim.state.step;
          sim.stepper->step(sim.state, *sim.model);
          for (int i = 0; i < 4; ++i) {
            const auto r = a.unit_kick(n, i);
            for (int c = 0; c < 2; ++c) {
              const double kick = s * r[c];
              const double pre = splitting == "lie" ? v0(c, i) : v0(c, i) + 0.5 * kick;
              const double v1 = e * pre + (splitting == "lie" ? kick : 0.5 * kick);
              const double x1 = x0(c, i) + (1 - e) / a.gamma * pre;
              CHECK(std::abs(sim.state.velocity(c, i) - v1) < 1e-12);
              CHECK(std::abs(sim.state.position(c, i) - x1) < 1e-12);
            }
          }
        }
        CHECK(sim.state.time == Approx(3 * dt).epsilon(1e-15));
      }
    }
}

// Reference: the cap judged by the model itself (evaluate(state, 0) projects; a history already
// on or inside the cap is returned unchanged, relative slack 1e-12) for every pair after every
// step, and history and pair list of equal length, in an agitated frictional packing whose
// neighbour list is rebuilt several times (each rebuild re-lays out the history, so the
// integrator's vectors are resized), with both splittings. The runs must stay finite.
TEST_CASE("lie and strang both run an agitated frictional packing through neighbour-list "
          "rebuilds",
          "[arkode][kicks][friction]") {
  for (const std::string splitting : {"lie", "strang"}) {
    {
      CAPTURE(splitting);
      std::ostringstream t;
      t << "[system]\nn = 100\nbox = [11.39, 20.39]\n" // area fraction 0.5
        << "[contact]\nkn = 2e5\nkt = 2e5\nmu = 0.1\ngamma_n = 5.0\n"
        << "[agitation]\ngamma = 1.0\nGamma = 6.0\n[initial]\nplacement = \"random\"\n"
        << "[integrator]\nstepper = \"arkode\"\ndt = 5e-4\nsplitting = \"" << splitting
        << "\"\n[run]\nsteps = 0\nseed = 20261213\n";
      Simulation sim = granudiff::build_simulation(granudiff::parse_scene(t.str(), {}));
      granudiff::Forces f;
      long contacts = 0, violations = 0, mismatched = 0;
      const int steps = 600;
      for (int k = 0; k < steps; ++k) {
        sim.stepper->step(sim.state, *sim.model);
        if (sim.state.history.size() != sim.state.pairs.size()) ++mismatched;
        sim.model->evaluate(sim.state, 0.0, f);
        contacts += f.contacts;
        for (std::size_t q = 0; q < f.history.size(); ++q)
          if (std::abs(f.history[q] - sim.state.history[q]) >
              1e-12 * std::abs(sim.state.history[q]) + 1e-300)
            ++violations;
      }
      CAPTURE(contacts, violations, mismatched, sim.model->neighbour_builds());
      REQUIRE(sim.state.velocity.allFinite());
      CHECK(mismatched == 0);
      CHECK(violations == 0);
      CHECK(contacts > steps); // contacts happen
      CHECK(sim.model->neighbour_builds() >= 3);
      // ARKODE's counters survive the resizes: one fixed step per macro step, and every force
      // evaluation is either an ARKODE right-hand side or a projection.
      const auto k = sim.stepper->counters();
      CHECK(k.at("integrator/steps") == steps);
      CHECK(k.at("integrator/rhs_evaluations") + k.at("integrator/projections") ==
            double(sim.stepper->force_evaluations()));
    }
  }
}

// Reference: the two splittings discretise the same SDE with the same kicks R^n, so their
// temperatures differ by a splitting error of first order in dt; for free disks the exact
// stationary values (arkode_erk.hpp) give T_lie / T_strang - 1 = gamma dt + O((gamma dt)^2).
// The agitated frictional packing above (from rest, T averaged over the second half of
// 0.3 time units) at dt = 5e-4 / 2^j, j = 0..3: the relative difference D_j must be positive
// and fall as dt^p with p = 1 +- 0.2 (the fitted slope over the four levels; measured 1.05,
// D_0 = 7.2e-4 = 1.4 gamma dt). A kick of the wrong size in either splitting (e.g. a Strang half
// kick of 0.55) leaves an O(1) difference that does not fall with dt.
TEST_CASE("lie and strang temperatures of an agitated frictional packing differ at first "
          "order in dt",
          "[arkode][kicks][friction]") {
  const double gamma = 1.0;
  std::vector<double> log_dt, log_difference;
  for (int level = 0; level < 4; ++level) {
    const double dt = 5e-4 / (1 << level);
    const int steps = 600 << level;
    std::map<std::string, double> temperature;
    for (const std::string splitting : {"lie", "strang"}) {
      std::ostringstream t;
      t << "[system]\nn = 100\nbox = [11.39, 20.39]\n" // area fraction 0.5
        << "[contact]\nkn = 2e5\nkt = 2e5\nmu = 0.1\ngamma_n = 5.0\n"
        << "[agitation]\ngamma = " << gamma << "\nGamma = 6.0\n"
        << "[initial]\nplacement = \"random\"\n"
        << "[integrator]\nstepper = \"arkode\"\ndt = " << dt << "\nsplitting = \"" << splitting
        << "\"\n[run]\nsteps = 0\nseed = 20261213\n";
      Simulation sim = granudiff::build_simulation(granudiff::parse_scene(t.str(), {}));
      double t_sum = 0;
      for (int k = 0; k < steps; ++k) {
        sim.stepper->step(sim.state, *sim.model);
        if (k >= steps / 2) t_sum += 0.5 * sim.state.velocity.square().sum() / sim.state.size();
      }
      REQUIRE(sim.state.velocity.allFinite());
      temperature[splitting] = t_sum / (steps / 2);
    }
    const double difference = temperature["lie"] / temperature["strang"] - 1;
    CAPTURE(level, dt, temperature["lie"], temperature["strang"], difference / (gamma * dt));
    CHECK(difference > 0);
    log_dt.push_back(std::log(dt));
    log_difference.push_back(std::log(std::abs(difference)));
  }
  // Least-squares slope of log D against log dt.
  const double n = static_cast<double>(log_dt.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t j = 0; j < log_dt.size(); ++j) {
    sx += log_dt[j];
    sy += log_difference[j];
    sxx += log_dt[j] * log_dt[j];
    sxy += log_dt[j] * log_difference[j];
  }
  const double order = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  CHECK(order == Approx(1.0).margin(0.2));
}

// Reference: free flight is exact (x1 = x0 + v dt). A State changed between steps, with the step
// counter left alone, must be integrated from its new values, not from ARKODE's own copy.
TEST_CASE("a State changed between steps is integrated from its new values", "[arkode]") {
  const std::string text = "[system]\nn = 4\nbox = [40.0, 40.0]\n[contact]\nmu = 0.1\n"
                           "[initial]\nposition = [[5.0, 5.0], [15.0, 5.0], [5.0, 15.0], "
                           "[15.0, 15.0]]\nvelocity = [[0.1, 0.0], [0.0, 0.0], [0.0, 0.0], "
                           "[0.0, 0.0]]\n[integrator]\nstepper = \"arkode\"\ndt = 0.01\n"
                           "[run]\nsteps = 0\n";
  Simulation sim = granudiff::build_simulation(granudiff::parse_scene(text, {}));
  sim.stepper->step(sim.state, *sim.model);
  CHECK(sim.state.position(0, 0) == Approx(5.001).epsilon(1e-14));
  sim.state.velocity(0, 0) = -0.3;
  sim.state.position(1, 2) += 0.01; // less than half the skin: no list rebuild
  sim.stepper->step(sim.state, *sim.model);
  CHECK(sim.state.position(0, 0) == Approx(5.001 - 0.003).epsilon(1e-14));
  CHECK(sim.state.position(1, 2) == Approx(15.01).epsilon(1e-14));
  CHECK(sim.model->neighbour_builds() == 1);
  CHECK(sim.state.velocity(0, 0) == -0.3);
}

// Reference: free flight. Grazing impacts whose largest overlap S e (S = R_0 + R_1, impact
// parameter S (1 - e)) is 1e-12 S or less exchange an impulse below 1e-10 (Hertz force
// Kn delta^{3/2} and damping gamma_n v_n over a contact of 2 sqrt(2 S e) / v), so after 100
// steps both disks are where free flight puts them, within 1e-10. The onsets are placed a
// fraction `off` of a step before a step end: there the onset's Newton steps on the gap, which
// aim at an overlap of a few rounding errors that such a contact never reaches, once left the
// macro step (ARKODE stop-time error, e = 1e-15, dt = 1e-3, off = 1e-3, damped).
TEST_CASE("grazing onsets near a step end: free flight within 1e-10, no ARKODE error",
          "[arkode][roots]") {
  const double S = 1.2, v = 1.0;
  for (const double e : {1e-12, 1e-14, 1e-15})
    for (const double dt : {1e-3, 5e-3})
      for (const double off : {0.3, 1e-3, 1e-6, 1e-9})
        for (const double gamma_n : {0.0, 5.0}) {
          CAPTURE(e, dt, off, gamma_n);
          TwoDisk p;
          p.kn = kKn;
          p.gamma_n = gamma_n;
          p.stepper = "arkode";
          p.dt = dt;
          const double b = S * (1 - e), t_onset = (37 - off) * dt;
          p.x1 = {p.x0[0] + std::sqrt(S * S - b * b) + v * t_onset, p.x0[1] + b};
          p.v0 = {v, 0.0};
          Simulation sim = granudiff::build_simulation(p.scene());
          const int steps = 100;
          for (int k = 0; k < steps; ++k)
            sim.stepper->step(sim.state, *sim.model);
          const auto& x = sim.state.position;
          CHECK(std::abs(x(0, 0) - (p.x0[0] + v * steps * dt)) < 1e-10);
          CHECK(std::abs(x(1, 0) - p.x0[1]) < 1e-10);
          CHECK(std::abs(x(0, 1) - p.x1[0]) < 1e-10);
          CHECK(std::abs(x(1, 1) - p.x1[1]) < 1e-10);
        }
}
