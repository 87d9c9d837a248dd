#pragma once
// The observer interface: read-only measurements scheduled on the absolute step number.
//
// Contract (when each hook runs, src/run/run_scene.cpp):
//  - begin(info, group): once when the production stage starts, and again after load() when a
//    run resumes from a checkpoint; `group` is the observer's own output group /name(), opened
//    as the checkpoint left it (streams go on appending), or null for a run without a file.
//  - observe(sample): after every step s of production with wants(s) true, and once for the
//    production's first state (s = info.first_step) if wants(it). The sample holds the step's
//    own force evaluation (Stepper::end_forces), taken only when some observer needs_forces().
//    An observer never changes the state, the model or the trajectory.
//  - save(archive) / load(archive): its accumulators, for a checkpoint; a resumed run's
//    observers end with exactly the data of the uninterrupted run.
//  - write(group): once at the end of production (accumulated results; a stream has already
//    written its data).
//  - summary(into): once at the end of production, after write: the observer's own part of the
//    run's summary (src/observables/observer_summary.hpp), if it has one.
// Adding an observable: one file pair here (the class; its keys, its ObserverSection and the
// description of its group, FileSchemaEntries, in its .cpp) and one row in
// src/observables/registry.cpp (README "How the code is organised").
#include "models/model.hpp"
#include "src/core/archive.hpp"
#include "src/core/contact_event.hpp"
#include "src/core/state.hpp"
#include "src/io/group.hpp"
#include "src/observables/observer_summary.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace granudiff {

// What every observer may know of the production stage.
struct ObserverInfo {
  const Model& model;
  std::int64_t first_step; // absolute step at which production starts
  std::int64_t last_step;  // ... and ends
  double dt;               // time per step (lag times are lag steps times this)
  std::uint64_t seed;      // run.seed (observers that choose disks choose by it)
};

struct Sample {
  const State& state;
  const Model& model;
  const Forces* forces;                    // null unless needs_forces()
  const std::vector<ContactEvent>& events; // located since the previous step
};

class Observer {
public:
  virtual ~Observer() = default;
  virtual std::string name() const = 0; // also its output group
  virtual bool wants(std::int64_t step) const = 0;
  virtual bool needs_forces() const { return false; }
  // Whether its output holds lag times, lag steps x dt: a production then needs one dt.
  virtual bool lags_in_time() const { return false; }
  virtual void begin(const ObserverInfo& info, const io::Group* group) { (void)info, (void)group; }
  virtual void observe(const Sample& sample) = 0;
  virtual void save(Archive& out) const = 0;
  virtual void load(const Archive& in) = 0;
  virtual void write(const io::Group& group) const = 0;
  virtual void summary(ObserverSummary& into) const { (void)into; }
};

} // namespace granudiff
