#pragma once
// Trajectory observer (group /trajectory, run.trajectory_every = k > 0): a frame at the first
// state of production and at every absolute step that is a multiple of k, streamed to the file:
//   time [F], step [F], position [F, N, 2] (unwrapped), velocity [F, N, 2], omega [F, N].
// It keeps nothing in memory; a resumed run appends to the datasets the checkpoint holds.
#include "src/observables/observer.hpp"

#include <optional>

namespace granudiff {

class TrajectoryObserver final : public Observer {
public:
  explicit TrajectoryObserver(std::int64_t every) : every_(every) {}
  std::string name() const override { return "trajectory"; }
  bool wants(std::int64_t step) const override { return step == first_ || step % every_ == 0; }
  void begin(const ObserverInfo& info, const io::Group* group) override;
  void observe(const Sample& sample) override;
  void save(Archive&) const override {}
  void load(const Archive&) override {}
  void write(const io::Group&) const override {}

private:
  std::int64_t every_;
  std::int64_t first_ = 0;
  std::optional<io::Series> time_, step_, position_, velocity_, omega_;
};

} // namespace granudiff
