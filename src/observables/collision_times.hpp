#pragma once
// Collision observer (group /collision, written when the stepper located any contact event:
// ARKODE's root finding in two-disk scenes): count (number of onsets), t_start (the first onset),
// t_end (the first release after it), as located by the stepper (Stepper::take_events).
#include "src/observables/observer.hpp"

#include <cmath>

namespace granudiff {

class CollisionObserver final : public Observer {
public:
  std::string name() const override { return "collision"; }
  bool wants(std::int64_t) const override { return true; }
  void observe(const Sample& sample) override;
  void save(Archive& out) const override;
  void load(const Archive& in) override;
  void write(const io::Group& group) const override;

  long count() const { return count_; }
  double t_start() const { return t_start_; }
  double t_end() const { return t_end_; }

private:
  long count_ = 0;
  double t_start_ = NAN, t_end_ = NAN;
};

} // namespace granudiff
