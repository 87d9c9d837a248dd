#include "src/observables/trajectory.hpp"

namespace granudiff {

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
