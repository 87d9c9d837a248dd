#include "src/run/run_scene.hpp"

#include "src/core/errors.hpp"
#include "src/io/checkpoint_file.hpp"
#include "src/io/output_file.hpp"
#include "src/io/packing_file.hpp"
#include "src/io/run_file.hpp"
#include "src/observables/registry.hpp"
#include "src/protocols/compress.hpp"
#include "src/run/checkpoint.hpp"
#include "src/run/progress.hpp"
#include "src/run/signals.hpp"
#include "src/run/stability.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <signal.h>

namespace granudiff {

namespace {

using Clock = std::chrono::steady_clock;

enum Stage : std::int64_t { calibrate = 0, equilibrate = 1, production = 2 };

// One name per stage, in the progress lines and the summary (README "Running a scene").
const char* stage_name(Stage s) {
  return s == calibrate ? "calibration" : s == equilibrate ? "equilibration" : "production";
}

std::string fmt(const char* format, double a, double b = 0, double c = 0) {
  char buffer[256];
  std::snprintf(buffer, sizeof buffer, format, a, b, c);
  return buffer;
}

class Runner {
public:
  Runner(const Scene& scene, RunOptions& options)
      : scene_(scene), o_(options), progress_(options.progress, scene.n) {}

  RunResult run();
  // The calibration stage alone (calibrate_temperature).
  CalibrationResult calibrate_only(Simulation& sim);

private:
  void log(const std::string& line) const {
    if (o_.log) o_.log(line);
  }
  void start_fresh();
  void resume(const CheckpointContent& c);
  void require_checkpoint_observers(const CheckpointContent& c) const;
  void enter(Stage stage);
  void begin_observers(bool fresh);
  void step_once();
  void check_stability(std::int64_t step);
  std::string continue_advice(double dt) const;
  // The groups of production whose lag times are lag steps x dt ("/displacement and /pdf"; ""
  // if none): they need one dt per production.
  std::string lag_observers() const {
    std::vector<std::string> names;
    for (const auto& ob : make_observers(scene_.observer_params()))
      if (ob->lags_in_time()) names.push_back("/" + ob->name());
    std::string out;
    for (std::size_t k = 0; k < names.size(); ++k)
      out += (k == 0 ? "" : k + 1 == names.size() ? " and " : ", ") + names[k];
    return out;
  }
  void observe();
  void save_checkpoint();
  void stop_for_signal(int signal);
  void close_stage_clock();
  RunResult finish();

  const Scene& scene_;
  RunOptions& o_;
  Simulation sim_;
  std::optional<OutputFile> out_;
  std::string checkpoint_;
  std::optional<Calibration> cal_;
  std::optional<StabilityGuard> guard_;
  // (step, dt before, dt after) of every resume that changed integrator.dt, in order.
  std::vector<double> dt_changes_;
  std::vector<std::unique_ptr<Observer>> observers_;
  std::vector<ContactEvent> events_;
  std::vector<double> mass_; // per disk, for the calibration (empty without one)
  Progress progress_;
  Stage stage_ = calibrate;
  std::int64_t stage_last_ = 0, first_ = 0, last_ = 0;
  StageSeconds seconds_;
  Clock::time_point stage_clock_ = Clock::now();
  std::int64_t resumed_at_ = -1;
  Stage checkpoint_stage_ = calibrate; // of the last checkpoint written or resumed from
  std::int64_t checkpoint_step_ = -1;
  bool prepared_ = false;
  std::string Gamma_source_ = "scene";
};

// ---- start -------------------------------------------------------------------------------------

// Whether a checkpoint is that of a finished production of the scene's run.steps.
bool finished_at_length(const CheckpointContent& c, std::int64_t steps) {
  const auto& s = c.parts.at("run").get_ints("stage");
  const std::int64_t step = c.parts.at("state").get_int("step");
  return s.at(0) == production && step == s.at(3) && s.at(3) - s.at(2) == steps;
}

void Runner::start_fresh() {
  if (!o_.out.empty()) {
    out_.emplace(o_.out, "run");
    out_->write_parameters(scene_.resolved);
  }
  if (scene_.phi && scene_.from.empty()) {
    // The packing, by the protocol and with the bits of `granudiff prepare`.
    log(fmt("granudiff: preparing the packing in-process: %.0f disks to phi %.4f", scene_.n,
            *scene_.phi));
    progress_.stage("preparation", 0, 0);
    const PreparedPacking p =
        prepare_packing(packing_params(scene_), *scene_.phi, [&](const CompressionStep& s) {
          progress_.update(s.index, 0, 0, s.measures.pressure);
        });
    progress_.end_stage();
    if (out_) {
      write_packing_group(out_->group("preparation"), p.record);
      write_compression_log(out_->group("preparation").group("compression"), p.log);
    }
    sim_ = build_simulation(scene_, &p.record);
    prepared_ = true;
  } else {
    sim_ = build_simulation(scene_);
  }
  seconds_.prepare = std::chrono::duration<double>(Clock::now() - stage_clock_).count();
  stage_clock_ = Clock::now();
  guard_.emplace(sim_);
  const auto& ag = scene_.agitation;
  if (ag && !ag->Gamma_from.empty()) {
    sim_.model->set_kick_strength(read_calibrated_Gamma(ag->Gamma_from, "agitation.Gamma_from"));
    Gamma_source_ = ag->Gamma_from;
  }
  if (ag && ag->calibration) {
    const CalibrationParams& c = *ag->calibration;
    cal_.emplace(c, ag->gamma, scene_.mass, sim_.integrator.dt, scene_.check_every);
    sim_.model->set_kick_strength(cal_->Gamma());
    Gamma_source_ = "calibrated";
    log(fmt("granudiff: calibrating Gamma to T = %g (tolerance %g)", c.temperature, c.tolerance));
    enter(calibrate);
  } else {
    enter(equilibrate);
  }
}

void Runner::resume(const CheckpointContent& c) {
  const Archive& run = c.parts.at("run");
  const auto& box = run.get_reals("box");
  sim_ = restore_simulation(scene_.model_params(), scene_.integrator,
                            Box{box.at(0), box.at(1), scene_.periodic},
                            load_state(c.parts.at("state")));
  sim_.model->load(c.parts.at("model"));
  sim_.stepper->load(c.parts.at("stepper"));
  if (sim_.model->agitation()) sim_.model->set_kick_strength(run.get_real("Gamma"));
  guard_.emplace(sim_, run.has("energy_reference") ? run.get_real("energy_reference") : -1.0);
  if (run.has("dt_changes")) dt_changes_ = run.get_reals("dt_changes");
  const auto& t = run.get_reals("seconds");
  seconds_ = {t.at(0), t.at(1), t.at(2), t.at(3)};
  const auto& s = run.get_ints("stage");
  stage_ = static_cast<Stage>(s.at(0));
  stage_last_ = s.at(1), first_ = s.at(2), last_ = s.at(3), prepared_ = s.at(4) != 0;
  if (stage_ == production && first_ + scene_.steps != last_) {
    // A run continued to another length: never below what it has already run.
    if (first_ + scene_.steps < sim_.state.step)
      throw InputError("run.steps", std::to_string(scene_.steps),
                       "must be at least the " + std::to_string(sim_.state.step - first_) +
                           " production steps the checkpoint " + checkpoint_ +
                           " has already run (a run is extended, never shortened)");
    log(fmt("granudiff: production extended from %.0f to %.0f steps", double(last_ - first_),
            double(scene_.steps)));
    last_ = stage_last_ = first_ + scene_.steps;
  }
  Gamma_source_ = scene_.agitation && scene_.agitation->calibration ? "calibrated"
                  : scene_.agitation && !scene_.agitation->Gamma_from.empty()
                      ? scene_.agitation->Gamma_from
                      : "scene";
  if (scene_.agitation && scene_.agitation->calibration) {
    const auto& ag = *scene_.agitation;
    cal_.emplace(*ag.calibration, ag.gamma, scene_.mass, sim_.integrator.dt, scene_.check_every);
    cal_->load(c.parts.at("calibration"));
  }
  resumed_at_ = checkpoint_step_ = sim_.state.step;
  checkpoint_stage_ = stage_;
  const double dt_before = checkpoint_dt(c.scene);
  if (dt_before != scene_.integrator.dt) {
    // Lag times of /displacement and /pdf are lag steps x dt: one dt per production.
    if (const std::string lags = lag_observers(); stage_ == production && !lags.empty())
      throw InputError("integrator.dt", fmt("%.10g", scene_.integrator.dt),
                       "may differ from the checkpoint's " + fmt("%.10g", dt_before) +
                           " only before production or without " + lags +
                           " (their lag times are steps x dt); the checkpoint " + checkpoint_ +
                           " is in production: start a new run from it with initial.from");
    dt_changes_.insert(dt_changes_.end(), {double(resumed_at_), dt_before, scene_.integrator.dt});
    log(fmt("granudiff: integrator.dt changed from %.10g to %.10g at step %.0f", dt_before,
            scene_.integrator.dt, double(resumed_at_)));
  }
  out_.emplace(OutputFile::resume(o_.out, checkpoint_));
  // /parameters holds the run length asked for last (every other key is the checkpoint's).
  out_->group("parameters").attribute("run.steps", (long long)scene_.steps);
  if (stage_ == production) {
    observers_ = make_observers(scene_.observer_params());
    for (auto& extra : o_.extra_observers)
      observers_.push_back(std::move(extra));
    require_checkpoint_observers(c);
    for (auto& ob : observers_)
      ob->load(c.parts.at("observer." + ob->name()));
    begin_observers(false);
  }
  log("granudiff: resumed from " + checkpoint_ + " at step " + std::to_string(resumed_at_) + " (" +
      stage_name(stage_) + ")");
  progress_.stage(stage_name(stage_), resumed_at_,
                  stage_ == calibrate ? 0 : std::max<std::int64_t>(0, stage_last_ - resumed_at_));
}

// A production checkpoint holds one part per observer: the resumed run must have the same
// observers (require_same_scene compares run.observers; this also covers a checkpoint written
// before run.observers existed, whose scene lacks the key).
void Runner::require_checkpoint_observers(const CheckpointContent& c) const {
  std::set<std::string> there, here;
  for (const auto& [part, archive] : c.parts)
    if (part.rfind("observer.", 0) == 0) there.insert(part.substr(9));
  for (const auto& ob : observers_)
    here.insert(ob->name());
  if (there == here) return;
  auto list = [](const std::set<std::string>& names) {
    std::string out;
    for (const std::string& n : names)
      out += (out.empty() ? "" : ", ") + n;
    return "[" + out + "]";
  };
  throw InputError("run.observers", list(here),
                   "must give the observers of the checkpoint " + checkpoint_ + ", " + list(there) +
                       " (a resumed production keeps its observers)");
}

// ---- stages ------------------------------------------------------------------------------------

void Runner::close_stage_clock() {
  const double dt = std::chrono::duration<double>(Clock::now() - stage_clock_).count();
  stage_clock_ = Clock::now();
  double& slot = stage_ == calibrate     ? seconds_.calibration
                 : stage_ == equilibrate ? seconds_.equilibration
                                         : seconds_.production;
  slot += dt;
}

void Runner::enter(Stage stage) {
  stage_ = stage;
  const std::int64_t now = sim_.state.step;
  if (stage == calibrate) {
    stage_last_ = -1; // open-ended
    progress_.stage(stage_name(stage), now, 0);
  } else if (stage == equilibrate) {
    stage_last_ = now + scene_.equilibrate;
    if (scene_.equilibrate > 0) progress_.stage(stage_name(stage), now, scene_.equilibrate);
  } else {
    first_ = now;
    last_ = stage_last_ = now + scene_.steps;
    progress_.stage(stage_name(stage), now, scene_.steps);
    observers_ = make_observers(scene_.observer_params());
    for (auto& extra : o_.extra_observers)
      observers_.push_back(std::move(extra));
    begin_observers(true);
  }
}

void Runner::begin_observers(bool fresh) {
  // The time per step is the simulation's own (the stepper's options), the one holder of dt.
  const ObserverInfo info{*sim_.model, first_, last_, sim_.integrator.dt, scene_.seed};
  for (auto& ob : observers_) {
    if (!out_) {
      ob->begin(info, nullptr);
      continue;
    }
    const io::Group group = out_->group(ob->name());
    ob->begin(info, &group);
  }
  if (fresh) observe(); // the first state of production
}

void Runner::observe() {
  const std::int64_t s = sim_.state.step;
  const Forces* forces = nullptr;
  for (auto& ob : observers_) {
    if (!ob->wants(s)) continue;
    if (ob->needs_forces() && !forces) forces = &sim_.stepper->end_forces(sim_.state, *sim_.model);
    ob->observe(Sample{sim_.state, *sim_.model, forces, events_});
  }
}

void Runner::step_once() {
  sim_.stepper->step(sim_.state, *sim_.model);
  events_ = sim_.stepper->take_events();
  const std::int64_t s = sim_.state.step;
  const bool checkpoint = out_ && scene_.checkpoint_every > 0 && s % scene_.checkpoint_every == 0;
  // A checkpoint is only written after a passing check, so that an unstable run can be resumed
  // from its last checkpoint with a smaller dt.
  bool check = s % scene_.check_every == 0 || s == stage_last_ || checkpoint;
  if (stage_ == calibrate) {
    if (cal_->after_step(sim_.state, mass_, o_.log))
      check = true; // the end of the stage
    else
      sim_.model->set_kick_strength(cal_->Gamma());
  }
  if (check) check_stability(s);
  if (stage_ == production) observe();
  if (checkpoint) save_checkpoint();
  if (const int signal = pending_signal()) stop_for_signal(signal);
  if (s == o_.interrupt_at) stop_for_signal(SIGTERM);
  if (check) {
    const double T =
        0.5 *
        (sim_.state.velocity.colwise().squaredNorm() * sim_.model->particles().mass.transpose())
            .sum() /
        sim_.state.size();
    progress_.update(s, sim_.state.time, T, NAN);
  }
}

// The guard's verdict, with the command that continues with the dt it suggests.
void Runner::check_stability(std::int64_t step) {
  try {
    guard_->check(sim_, step);
  } catch (const UnstableRun& e) {
    if (e.suggested_dt <= 0) throw;
    throw UnstableRun(std::string(e.what()) + "; " + continue_advice(e.suggested_dt),
                      e.suggested_dt);
  }
}

// How to go on at integrator.dt = dt: from the last checkpoint where there is one (README
// "Checkpoint and resume": in production with /displacement or /pdf, whose lag times need one
// dt, as a new run from it; else with --resume).
std::string Runner::continue_advice(double dt) const {
  const std::string set = "--set integrator.dt=" + fmt("%.3g", dt);
  if (o_.out.empty() || checkpoint_step_ < 0)
    return "run again with " + set + " (no checkpoint to continue from)";
  const std::string at = " (step " + std::to_string(checkpoint_step_) + ")";
  const std::string lags = checkpoint_stage_ == production ? lag_observers() : "";
  if (!lags.empty() && !scene_.periodic)
    return "run again with " + set + " (the checkpoint is in production with " + lags +
           ", whose lag times need one dt, and a start file must be periodic)";
  if (!lags.empty()) {
    // The keys of a start that exclude initial.from (the checkpoint gives box and state).
    std::string unset;
    for (const char* key : {"system.box", "initial.position", "initial.placement",
                            "initial.velocity", "initial.omega"}) {
      const std::string k = key;
      const auto* section = scene_.resolved[k.substr(0, k.find('.'))].as_table();
      if (section && section->contains(k.substr(k.find('.') + 1))) unset += " --unset " + k;
    }
    return "start a new run from the last checkpoint" + at + ": the same command with" + unset +
           " " + set + " --set initial.from=" + checkpoint_ + " and another --out";
  }
  return "continue from the last checkpoint" + at + ": the same command with --resume " + set;
}

void Runner::save_checkpoint() {
  close_stage_clock();
  sim_.model->release_buffers(); // the peak memory: README "Memory"
  checkpoint_stage_ = stage_;
  checkpoint_step_ = sim_.state.step;
  // Part by part, each freed once written (CheckpointWriter: the peak memory).
  CheckpointWriter w(checkpoint_, *out_, scene_text(scene_.resolved));
  save_state(sim_.state, [&w](const Archive& a) { w.write_part("state", a); });
  const auto part = [&w](const std::string& name, const auto& saver) {
    Archive a;
    saver.save(a);
    w.write_part(name, a);
  };
  part("model", *sim_.model);
  part("stepper", *sim_.stepper);
  Archive run;
  run.put_reals("box", {sim_.model->box().lx, sim_.model->box().ly});
  run.put_real("Gamma", sim_.model->agitation() ? sim_.model->agitation()->Gamma : 0.0);
  run.put_reals("seconds", {seconds_.prepare, seconds_.calibration, seconds_.equilibration,
                            seconds_.production});
  run.put_ints("stage", {stage_, stage_last_, first_, last_, prepared_});
  run.put_real("energy_reference", guard_->reference_energy());
  if (!dt_changes_.empty()) run.put_reals("dt_changes", dt_changes_);
  w.write_part("run", run);
  if (cal_) part("calibration", *cal_);
  if (stage_ == production)
    for (const auto& ob : observers_)
      part("observer." + ob->name(), *ob);
  w.commit();
}

void Runner::stop_for_signal(int signal) {
  progress_.end_stage();
  const std::string name = signal == SIGINT ? "SIGINT" : signal == SIGTERM ? "SIGTERM" : "a signal";
  const std::string at = "interrupted by " + name + " at step " + std::to_string(sim_.state.step);
  if (!out_) throw Interrupted(signal, at + " (no --out, so no checkpoint: nothing to resume)");
  save_checkpoint();
  out_->discard(); // the checkpoint holds everything written so far
  throw Interrupted(signal, at + "; checkpoint " + checkpoint_ +
                                " written; continue with the same command and --resume");
}

RunResult Runner::run() {
  if (scene_.agitation && scene_.agitation->calibration) // only the calibration reads it
    mass_.assign(scene_.n, scene_.mass);
  if (!o_.out.empty()) {
    check_output_path(o_.out);
    checkpoint_ = checkpoint_path(o_.out);
  }
  if (o_.resume && o_.out.empty())
    throw InputError("--resume", "(given)", "needs --out RUN.h5: the checkpoint sits beside it");
  const SignalGuard guard;
  namespace fs = std::filesystem;
  const bool has_output = !o_.out.empty() && fs::exists(o_.out);
  const bool has_checkpoint = !o_.out.empty() && fs::exists(checkpoint_);
  if (o_.resume && has_checkpoint) {
    const CheckpointContent c = read_checkpoint(checkpoint_);
    std::set<std::string> may_differ{"integrator.dt", "run.steps"};
    // A checkpoint written before run.observers existed: its observers are its parts
    // (require_checkpoint_observers).
    if (!scene_has_key(c.scene, "run.observers")) may_differ.insert("run.observers");
    // A checkpoint from before contact.normal existed is of the Hertz law.
    if (!scene_has_key(c.scene, "contact.normal") && scene_.normal == "hertz")
      may_differ.insert("contact.normal");
    require_same_scene(c.scene, scene_.resolved, checkpoint_, may_differ);
    if (has_output && finished_at_length(c, scene_.steps)) {
      log("granudiff: " + o_.out + " has finished its " + std::to_string(scene_.steps) +
          " production steps: nothing to do (a larger run.steps extends it)");
      RunResult r;
      r.already_finished = true;
      return r;
    }
    resume(c);
  } else {
    if (has_output && !o_.force)
      throw InputError("--out", o_.out,
                       o_.resume ? "has finished and has no checkpoint " + checkpoint_ +
                                       " to continue from: give --force to run it again from "
                                       "the start, or another --out"
                                 : "exists: give --resume to continue or extend it, --force to "
                                   "replace it (once the new run is complete), or another --out");
    if (has_checkpoint && !o_.force)
      throw InputError("--out", o_.out,
                       "has the checkpoint " + checkpoint_ +
                           " of an interrupted run beside it: give --resume to continue it, "
                           "--force to start over, or another --out");
    if (o_.resume) log("granudiff: no checkpoint " + checkpoint_ + ": starting from the beginning");
    start_fresh();
  }
  while (true) {
    const std::int64_t s = sim_.state.step;
    if (stage_ == calibrate && cal_->done()) {
      close_stage_clock();
      progress_.end_stage();
      sim_.model->set_kick_strength(cal_->result().Gamma);
      enter(equilibrate);
    } else if (stage_ == equilibrate && s >= stage_last_) {
      close_stage_clock();
      progress_.end_stage();
      enter(production);
    } else if (stage_ == production && s >= last_) {
      close_stage_clock();
      progress_.end_stage();
      return finish();
    } else {
      step_once();
    }
  }
}

// ---- the end -----------------------------------------------------------------------------------

RunResult Runner::finish() {
  RunResult r;
  ObserverSummary summary;
  for (const auto& ob : observers_)
    ob->summary(summary);
  if (summary.thermo) r.thermo = *summary.thermo;
  r.diffusion = summary.diffusion;
  if (cal_) {
    r.calibration = cal_->result();
    const CalibrationParams& c = *scene_.agitation->calibration;
    r.temperature_outside_tolerance =
        std::abs(r.thermo.temperature.mean / c.temperature - 1) > c.tolerance;
  }
  r.Gamma = sim_.model->agitation() ? sim_.model->agitation()->Gamma : 0.0;
  r.Gamma_source = Gamma_source_;
  r.seconds = seconds_;
  r.particle_steps_per_second =
      seconds_.production > 0 ? double(scene_.n) * scene_.steps / seconds_.production : 0;
  r.neighbour_builds = sim_.model->neighbour_builds();
  r.force_evaluations = sim_.stepper->force_evaluations();
  r.first_step = first_;
  r.last_step = last_;
  r.resumed_at = resumed_at_;
  r.prepared = prepared_;

  if (out_) {
    // The continuation state: production can go on from here to a longer run.steps (kept
    // whatever run.checkpoint_every, so that extending needs no option of the first run).
    save_checkpoint();
    for (const auto& ob : observers_)
      ob->write(out_->group(ob->name()));
    const State& s = sim_.state;
    const Box& box = sim_.model->box();
    RunFileEnd e;
    e.temperature = r.thermo.temperature;
    e.pressure = r.thermo.pressure;
    e.pressure_contact = r.thermo.pressure_contact.mean;
    e.pressure_over_kn = r.thermo.pressure.mean / sim_.model->normal_stiffness();
    e.contact_number = r.thermo.contact_number.mean;
    e.neighbour_builds = r.neighbour_builds;
    e.force_evaluations = r.force_evaluations;
    e.Gamma = r.Gamma;
    e.Gamma_source = r.Gamma_source;
    e.first_step = first_;
    e.prepared_in_process = prepared_;
    e.prepare_seconds = seconds_.prepare;
    e.calibration_seconds = seconds_.calibration;
    e.equilibration_seconds = seconds_.equilibration;
    e.production_seconds = seconds_.production;
    e.particle_steps_per_second = r.particle_steps_per_second;
    e.counters = sim_.stepper->counters();
    for (std::size_t k = 0; k + 2 < dt_changes_.size(); k += 3) {
      e.dt_change_step.push_back(static_cast<long long>(dt_changes_[k]));
      e.dt_before.push_back(dt_changes_[k + 1]);
      e.dt_after.push_back(dt_changes_[k + 2]);
    }
    if (r.calibration) {
      const CalibrationResult& c = *r.calibration;
      e.calibration = CalibrationRecord{c.temperature_target,
                                        c.Gamma_initial,
                                        !r.temperature_outside_tolerance,
                                        {c.temperature, c.temperature_error},
                                        c.equilibration_steps,
                                        c.rounds,
                                        c.equilibration_time};
    }
    // The final state's own attributes (its pressure and contact number are not measured
    // here: /summary has production's averages).
    PackingRecord& f = e.final_attributes;
    f.time = s.time;
    f.step = s.step;
    f.lx = box.lx;
    f.ly = box.ly;
    f.phi = scene_.disk_area() / (f.lx * f.ly);
    f.energy = sim_.model->elastic_energy(s) / scene_.n;
    f.seed = static_cast<long long>(scene_.seed);
    write_run_end(*out_, e, s, sim_.model->particles().radius);
    out_->finish();
  }
  r.sim = std::move(sim_);
  return r;
}

CalibrationResult Runner::calibrate_only(Simulation& sim) {
  const Scene& sc = scene_;
  const auto& ag = *sc.agitation;
  for (int i = 0; i < sc.n; ++i)
    mass_.push_back(sc.mass);
  Calibration cal(*ag.calibration, ag.gamma, sc.mass, sim.integrator.dt, sc.check_every);
  sim.model->set_kick_strength(cal.Gamma());
  StabilityGuard guard(sim);
  while (true) {
    sim.stepper->step(sim.state, *sim.model);
    const bool done = cal.after_step(sim.state, mass_, o_.log);
    if (done || sim.state.step % sc.check_every == 0) guard.check(sim, sim.state.step);
    if (done) break;
    sim.model->set_kick_strength(cal.Gamma());
  }
  sim.model->set_kick_strength(cal.result().Gamma);
  return cal.result();
}

} // namespace

RunResult run_scene(const Scene& scene, RunOptions& options) {
  return Runner(scene, options).run();
}

SimulationParams simulation_params(const Scene& scene) {
  SimulationParams p;
  p.model = scene.model_params();
  p.integrator = scene.integrator;
  p.lx = scene.lx, p.ly = scene.ly;
  p.periodic = scene.periodic;
  p.phi = scene.phi;
  p.from = scene.from;
  p.placement = scene.placement;
  p.position = scene.position;
  p.velocity = scene.velocity;
  p.omega = scene.omega;
  return p;
}

Simulation build_simulation(const Scene& scene, const PackingRecord* start) {
  return build_simulation(simulation_params(scene), start);
}

PackingParams packing_params(const Scene& scene) {
  PackingParams p;
  p.model = scene.model_params();
  p.lx = scene.lx, p.ly = scene.ly;
  p.placement = scene.placement;
  p.position = scene.position;
  p.prepare = scene.prepare;
  p.preparation_key = preparation_key(scene.resolved);
  return p;
}

CalibrationResult calibrate_temperature(const Scene& scene, Simulation& sim,
                                        const std::function<void(const std::string&)>& log) {
  RunOptions options;
  options.log = log;
  return Runner(scene, options).calibrate_only(sim);
}

} // namespace granudiff
