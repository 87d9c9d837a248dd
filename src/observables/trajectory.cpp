#include "src/observables/trajectory.hpp"

#include "src/io/file_schema.hpp"

namespace granudiff {

namespace {

// The description of /trajectory (src/io/file_schema.hpp).
const FileSchemaEntries kSchema{[](const FileSchemaEntries::Add& add) {
  using namespace schema_units;
  add("/trajectory", kGroup,
      "frames at production start and every run.trajectory_every absolute steps");
  add("/trajectory/time", "time", "[F] simulated time of each frame");
  add("/trajectory/step", "steps", "[F] absolute step of each frame");
  add("/trajectory/position", "length", "[F, N, 2] positions, unwrapped");
  add("/trajectory/velocity", "length/time", "[F, N, 2] velocities");
  add("/trajectory/omega", "1/time", "[F, N] spins, counter-clockwise positive");
}};

} // namespace

void TrajectoryObserver::begin(const ObserverInfo& info, const io::Group* group) {
  first_ = info.first_step;
  if (!group) return; // no file: nothing to stream to
  const io::Group& g = *group;
  const hsize_t n = static_cast<hsize_t>(info.model.particles().size());
  time_.emplace(g.series("time", {}));
  step_.emplace(g.count_series("step", {}));
  position_.emplace(g.series("position", {n, 2}));
  velocity_.emplace(g.series("velocity", {n, 2}));
  omega_.emplace(g.series("omega", {n}));
}

void TrajectoryObserver::observe(const Sample& s) {
  if (!time_) return;
  // Eigen's column-major 2 x N layout is exactly the row-major [N, 2] record.
  const std::int64_t step = s.state.step;
  time_->append(&s.state.time);
  step_->append(&step);
  position_->append(s.state.position.data());
  velocity_->append(s.state.velocity.data());
  omega_->append(s.state.omega.data());
}

} // namespace granudiff
