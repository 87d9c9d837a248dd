#include "src/run/simulation.hpp"

#include "models/make_model.hpp"
#include "src/core/errors.hpp"
#include "src/io/packing_file.hpp"
#include "src/io/run_writer.hpp"
#include "src/observables/thermo.hpp"
#include "src/protocols/placement.hpp"

#include <chrono>
#include <cmath>
#include <sstream>
#include <vector>

namespace granudiff {

namespace {
constexpr double kUnstableOverlap = 0.2; // delta / (R_i + R_j) beyond which Hertz is meaningless

void reject_overlaps(const Simulation& sim) {
  Forces f;
  sim.model->evaluate(sim.state, 0.0, f);
  if (f.contacts == 0) return;
  const auto& x = sim.state.position;
  const auto& r = sim.model->particles().radius;
  for (const Pair& p : sim.state.pairs) {
    double dx = x(0, p.i) - x(0, p.j), dy = x(1, p.i) - x(1, p.j);
    if (sim.model->box().periodic) minimum_image<true>(sim.model->box(), dx, dy);
    const double gap = std::sqrt(dx * dx + dy * dy) - r[p.i] - r[p.j];
    if (gap < 0) {
      std::ostringstream what;
      what << "disks " << p.i << " and " << p.j << " overlap by " << -gap;
      throw InputError("initial.position", what.str(), "initial disks must not overlap");
    }
  }
}

// Mean and standard error from 10 block averages (samples are time-correlated).
std::pair<double, double> block_mean(const std::vector<double>& x) {
  if (x.empty()) return {NAN, NAN};
  double mean = 0;
  for (double v : x)
    mean += v;
  mean /= x.size();
  const std::size_t blocks = 10, size = x.size() / blocks;
  if (size == 0) return {mean, NAN};
  double var = 0;
  for (std::size_t b = 0; b < blocks; ++b) {
    double m = 0;
    for (std::size_t k = 0; k < size; ++k)
      m += x[b * size + k];
    m /= size;
    var += (m - mean) * (m - mean);
  }
  return {mean, std::sqrt(var / (blocks * (blocks - 1)))};
}
} // namespace

// Positions, box and contact histories from a packing file (initial.from); its N and radii must
// be the scene's, and so must its phi when the scene gives system.phi.
void start_from_packing(Simulation& sim) {
  Scene& sc = sim.scene;
  const PackingRecord p = read_packing(sc.from);
  const std::string file = "\"" + sc.from + "\"";
  if (p.position.cols() != sc.n)
    throw InputError("system.n", std::to_string(sc.n),
                     "must equal the N = " + std::to_string(p.position.cols()) +
                         " of the packing " + file);
  const Particles expected = Particles::binary(sc.n, sc.r_small, sc.r_large, sc.mass);
  if (((p.radius - expected.radius).abs() > 1e-12 * expected.radius).any())
    throw InputError("system.radii",
                     "[" + std::to_string(sc.r_small) + ", " + std::to_string(sc.r_large) + "]",
                     "must equal the radii of the packing " + file);
  if (!sc.periodic)
    throw InputError("system.periodic", "false",
                     "must be true with initial.from: packings are periodic");
  if (sc.phi && std::abs(*sc.phi - p.phi) > 1e-9 * p.phi) {
    std::ostringstream what;
    what.precision(10);
    what << "must equal the phi = " << p.phi << " of the packing " << file
         << " (prepare it again at this system.phi)";
    std::ostringstream v;
    v.precision(10);
    v << *sc.phi;
    throw InputError("system.phi", v.str(), what.str());
  }
  sc.lx = p.lx;
  sc.ly = p.ly;
  validate_box(sc); // e.g. a skin too large for the packing's box
  toml::array box;
  box.push_back(p.lx);
  box.push_back(p.ly);
  sc.resolved["system"].as_table()->insert_or_assign("box", std::move(box));
  sim.state.position = p.position;
  if (sc.frictional()) {
    sim.state.pairs = p.pairs;
    sim.state.history = p.history;
  }
}

Simulation build_simulation(const Scene& scene) {
  Simulation sim;
  sim.scene = scene;
  State& s = sim.state;
  if (!scene.from.empty()) start_from_packing(sim);
  sim.model = make_model(sim.scene);
  sim.stepper = make_stepper(scene.integrator);
  if (scene.from.empty())
    s.position = scene.placement == "random"
                     ? place_randomly(sim.model->particles().radius, sim.model->box(), scene.seed)
                     : scene.position;
  s.velocity = scene.velocity;
  s.omega = scene.omega;
  sim.model->refresh_pairs(s);
  if (scene.from.empty()) reject_overlaps(sim); // a packing's disks touch, by design
  return sim;
}

void check_stable(const Simulation& sim, std::int64_t step) {
  const Scene& sc = sim.scene;
  const State& s = sim.state;
  if (!s.position.allFinite() || !s.velocity.allFinite() || !s.omega.allFinite())
    throw UnstableRun("unstable run: non-finite positions or velocities at step " +
                      std::to_string(step) + "; reduce integrator.dt (now " +
                      std::to_string(sc.integrator.dt) + ")");
  const double peak = sim.model->take_peak_overlap();
  if (peak > kUnstableOverlap)
    throw UnstableRun("unstable run: overlap " + std::to_string(peak) + " (R_i + R_j) by step " +
                      std::to_string(step) + " exceeds 0.2; reduce integrator.dt (now " +
                      std::to_string(sc.integrator.dt) + ") or the agitation");
}

RunSummary run_simulation(Simulation& sim, RunWriter* writer) {
  const Scene& sc = sim.scene;
  State& s = sim.state;
  Forces probe;
  std::vector<double> temperature, p_kin, p_con, z;
  const std::int64_t every = sc.trajectory_every;
  if (writer && every > 0) writer->append_frame(s);

  const auto start = std::chrono::steady_clock::now();
  for (std::int64_t k = 1; k <= sc.steps; ++k) {
    sim.stepper->step(s, *sim.model);
    if (writer && every > 0 && k % every == 0) writer->append_frame(s);
    if (k % sc.check_every != 0 && k != sc.steps) continue;
    // Observer: a pure evaluation with the stored history, never changing the trajectory.
    sim.model->evaluate(s, 0.0, probe);
    check_stable(sim, k);
    if (2 * k > sc.steps) {
      const ThermoSample t = measure_thermo(s, *sim.model, probe);
      temperature.push_back(t.temperature);
      p_kin.push_back(t.pressure_kinetic);
      p_con.push_back(t.pressure_contact);
      z.push_back(t.contact_number);
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  RunSummary out;
  std::tie(out.temperature, out.temperature_error) = block_mean(temperature);
  out.pressure_contact = block_mean(p_con).first;
  out.pressure = block_mean(p_kin).first + out.pressure_contact;
  out.contact_number = block_mean(z).first;
  out.wall_seconds = seconds;
  out.particle_steps_per_second = seconds > 0 ? double(s.size()) * sc.steps / seconds : 0;
  out.neighbour_builds = sim.model->neighbour_builds();
  out.force_evaluations = sim.stepper->force_evaluations();
  return out;
}

} // namespace granudiff
