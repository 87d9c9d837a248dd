#pragma once
// The ARKODE stepper's resume bookkeeping (README "Steppers", "Restarts"): ERKStep's own
// counters (they cannot be set, so a resumed run keeps offsets), what a checkpoint tells the
// first step of a resumed run, and how many resets and evaluations that step must count to
// equal the uninterrupted run's counters.
#include "src/core/archive.hpp"

#include <array>

namespace granudiff::arkode {

struct ErkCounts {
  long steps = 0, attempts = 0, rhs_evaluations = 0, error_test_failures = 0;
};

// ERKStep's counters of `mem` (zeros without memory).
ErkCounts erk_counts(void* mem);

struct Resume {
  ErkCounts offset;          // ERKStep's counters at the checkpoint
  bool would_resize = false; // the uninterrupted run resizes ARKODE at its next step
  bool would_reset = false;  // ... or resets it (a kick or a list rebuild since)
  double time = 0;           // else ARKODE's own time t_n there (it may lag State::time by ulps)
  double step_size = 0;      // ARKODE's current step size (adaptive)
  bool has_directions = false;
  std::array<int, 2> directions{0, 0}; // root directions in force (two-disk scenes)

  // Whether the resumed run creates ARKODE at State::time (else at `time`).
  bool at_state_time() const { return would_reset || would_resize; }
  // Resets and resizes the uninterrupted run makes at its next step; `strang_kick`: that step
  // starts with a Strang half kick (a reset of its own).
  long uninterrupted_resets(bool strang_kick) const;
};

// The resume fields of an ARKODE archive (names "arkode.*"; `offset` from "arkode.erk_counts").
Resume read_resume(const Archive& in, const ErkCounts& offset);

} // namespace granudiff::arkode
