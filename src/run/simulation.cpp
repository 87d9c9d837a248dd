#include "src/run/simulation.hpp"

#include "models/contact_geometry.hpp"
#include "models/make_model.hpp"
#include "src/core/errors.hpp"
#include "src/io/checkpoint_file.hpp"
#include "src/io/packing_file.hpp"
#include "src/protocols/placement.hpp"
#include "src/run/checkpoint.hpp"

#include <cmath>
#include <sstream>

namespace granudiff {

namespace {
std::string show(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

void reject_overlaps(const Simulation& sim) {
  Forces f;
  sim.model->evaluate(sim.state, 0.0, f);
  if (f.contacts == 0) return;
  const auto& x = sim.state.position;
  const auto& r = sim.model->particles().radius;
  for (const Pair& p : sim.state.pairs) {
    const Separation d = separation(sim.model->box(), x, p.i, p.j);
    const double gap = -pair_geometry(d.dx, d.dy, d.r2(), r[p.i] + r[p.j]).delta;
    if (gap < 0) {
      std::ostringstream what;
      what << "disks " << p.i << " and " << p.j << " overlap by " << -gap;
      throw InputError("initial.position", what.str(), "initial disks must not overlap");
    }
  }
}

// initial.from: a packing, a run file (its final state) or a checkpoint (the state it holds).
PackingRecord read_start_file(const SimulationParams& params) {
  if (!is_checkpoint_file(params.from)) {
    std::string kind;
    return read_start(params.from, kind);
  }
  const CheckpointContent c = read_checkpoint(params.from, "initial.from");
  State s = load_state(c.parts.at("state"));
  const auto& box = c.parts.at("run").get_reals("box");
  PackingRecord p;
  p.position = std::move(s.position);
  p.velocity = std::move(s.velocity);
  p.omega = std::move(s.omega);
  p.time = s.time;
  p.step = s.step;
  p.pairs = s.pairs;
  p.history = s.history.size() == s.pairs.size() ? std::move(s.history)
                                                 : std::vector<double>(s.pairs.size());
  p.lx = box.at(0);
  p.ly = box.at(1);
  const ModelParams& m = params.model;
  p.radius = Particles::binary(m.n, m.r_small, m.r_large, m.mass).radius;
  p.phi = m.disk_area() / (p.lx * p.ly);
  return p;
}

// A start file must match the parameters: N, radii, periodicity and (when given) phi.
void check_start(const SimulationParams& params, const PackingRecord& p) {
  const ModelParams& m = params.model;
  const std::string file = "\"" + params.from + "\"";
  if (p.position.cols() != m.n)
    throw InputError("system.n", std::to_string(m.n),
                     "must equal the N = " + std::to_string(p.position.cols()) +
                         " of the packing " + file);
  const Particles expected = Particles::binary(m.n, m.r_small, m.r_large, m.mass);
  if (((p.radius - expected.radius).abs() > 1e-12 * expected.radius).any())
    throw InputError("system.radii", "[" + show(m.r_small) + ", " + show(m.r_large) + "]",
                     "must equal the radii of the packing " + file);
  if (!params.periodic)
    throw InputError("system.periodic", "false",
                     "must be true with initial.from: packings are periodic");
  if (params.phi && std::abs(*params.phi - p.phi) > 1e-9 * p.phi)
    throw InputError("system.phi", show(*params.phi),
                     "must equal the phi = " + show(p.phi) + " of " + file +
                         " (--set system.phi=" + show(p.phi) + " runs it as it is)");
}
} // namespace

Simulation build_simulation(const SimulationParams& params, const PackingRecord* start) {
  Simulation sim;
  sim.integrator = params.integrator;
  State& s = sim.state;
  PackingRecord read;
  if (!start && !params.from.empty()) {
    read = read_start_file(params);
    start = &read;
  }
  Box box{params.lx, params.ly, params.periodic};
  if (start) {
    check_start(params, *start);
    box = Box{start->lx, start->ly, true};
    validate_box(params.model, box.lx, box.ly, params.periodic); // the start's box and the skin
  }
  sim.model = make_model(params.model, box);
  sim.stepper = make_stepper(params.integrator);
  // A record read here is moved into the State (not held twice while the model and the first
  // neighbour list are built: the set-up's peak memory at large N); a caller's is copied.
  const auto take = [owned = start == &read](auto& mine, const auto& theirs) {
    return owned ? std::move(mine) : theirs;
  };
  if (start) {
    s.position = take(read.position, start->position);
    s.velocity = start->velocity.size() ? take(read.velocity, start->velocity) : params.velocity;
    s.omega = start->omega.size() ? take(read.omega, start->omega) : params.omega;
    s.time = start->time;
    s.step = start->step;
    if (params.model.frictional()) {
      s.pairs = take(read.pairs, start->pairs);
      s.history = take(read.history, start->history);
    }
    read = PackingRecord{};
  } else {
    s.position = params.placement == "random"
                     ? place_randomly(sim.model->particles().radius, box, params.model.seed)
                     : params.position;
    s.velocity = params.velocity;
    s.omega = params.omega;
  }
  // Velocities and spins are empty when zero (src/scene/simulation_params.hpp).
  if (s.velocity.size() == 0) s.velocity = Eigen::Array2Xd::Zero(2, s.position.cols());
  if (s.omega.size() == 0) s.omega = Eigen::ArrayXd::Zero(s.position.cols());
  sim.model->refresh_pairs(s);
  if (!start) reject_overlaps(sim); // a packing's disks touch, by design
  return sim;
}

Simulation restore_simulation(const ModelParams& model, const StepperOptions& integrator,
                              const Box& box, State state) {
  Simulation sim;
  sim.integrator = integrator;
  sim.state = std::move(state);
  sim.model = make_model(model, box);
  sim.stepper = make_stepper(integrator);
  return sim;
}

} // namespace granudiff
