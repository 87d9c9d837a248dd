#pragma once
// Contact events of the ARKODE stepper in two-disk scenes: ARKODE root finding on the model's
// event functions (Model::event_functions: the gap, and with damping the unclamped normal
// force), restarts at every root so that no step straddles a non-smooth point of the force law,
// and the onset and release events with their Newton-refined times (Stepper::take_events).
//
// Restarts. The step that found a root is redone up to it from its saved start (root finding
// off), then ARKODE is reset there. At onset the restart is moved (Newton steps on the gap,
// then a bridge of a few rounding errors) to just inside the contact, so that no stage sees the
// wrong side of the force jump of the normal damping. Root directions: only the crossing that
// can come next, from the signs of the event functions (after a kick or a reset), or the
// reverse of the crossing just found (after a root: the restart sits a rounding error from the
// root, on either side, and must not find it again).
#include "integrators/arkode/erk_core.hpp"
#include "integrators/stepper.hpp"

#include <array>
#include <vector>

namespace granudiff::arkode {

class ContactRoots {
public:
  // `core`: the stepper's SUNDIALS handles (memory, vector, checks); never its fields.
  explicit ContactRoots(ErkCore& core) : core_(core) {}

  // Root finding on (after ERKStepCreate or a restep without it).
  void enable();
  // Root directions from the signs of the event functions at `state`, or, after a root, the
  // reverse of the crossing found.
  void set_directions(const State& state, const std::array<int, 2>* found = nullptr);
  // Given directions (restored from a checkpoint).
  void set_directions(const std::array<int, 2>& direction);
  const std::array<int, 2>& directions() const { return direction_; }

  // One macro step of `state` (the State ARKODE's vector wraps) from t0 to t1 in ARKODE's
  // one-step mode, restarting at every root.
  void integrate(State& state, const Model& model, double t0, double t1);

  long root_returns() const { return root_returns_; }
  long resets() const { return resets_; } // ERKStepReset calls made here
  // Counters restored from a checkpoint (the resets are then counted by the stepper).
  void set_counts(long root_returns) {
    root_returns_ = root_returns;
    resets_ = 0;
  }
  // Events located since the last take(); pending() for checkpoints.
  std::vector<ContactEvent> take();
  const std::vector<ContactEvent>& pending() const { return events_; }
  void set_pending(std::vector<ContactEvent> e) { events_ = std::move(e); }

private:
  double handle_root(State& state, const Model& model, double t_root, double t_end);
  void restep_to(State& state, double t);
  void save_prev(const State& state, double t);
  void reset_at(double t);
  static int root_fn(sunrealtype, N_Vector v, sunrealtype* g, void* data);

  ErkCore& core_;
  double t_prev_ = 0; // start of the internal step in progress, and y there
  std::vector<double> y_prev_;
  std::array<int, 2> direction_{0, 0};
  long root_returns_ = 0;
  long resets_ = 0;
  std::vector<ContactEvent> events_;
};

} // namespace granudiff::arkode
