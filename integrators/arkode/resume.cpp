#include "integrators/arkode/resume.hpp"

#include <arkode/arkode_erkstep.h>

namespace granudiff::arkode {

ErkCounts erk_counts(void* mem) {
  ErkCounts c;
  if (!mem) return c;
  long expsteps = 0, accsteps = 0;
  ERKStepGetTimestepperStats(mem, &expsteps, &accsteps, &c.attempts, &c.rhs_evaluations,
                             &c.error_test_failures);
  ERKStepGetNumSteps(mem, &c.steps);
  return c;
}

// What the uninterrupted run does at its next step (ArkodeErk's step): a resize, then a reset
// only for a Strang half kick; else one reset if anything changed y behind ARKODE's back (a
// kick, a rebuild, a Strang half kick), else nothing.
long Resume::uninterrupted_resets(bool strang_kick) const {
  return would_resize ? 1 + (strang_kick ? 1 : 0) : (would_reset || strang_kick ? 1 : 0);
}

Resume read_resume(const Archive& in, const ErkCounts& offset) {
  Resume r;
  r.offset = offset;
  r.would_reset = in.get_int("arkode.would_reset") != 0;
  r.would_resize = in.get_int("arkode.would_resize") != 0;
  r.time = in.get_real("arkode.time");
  r.step_size = in.get_real("arkode.step_size");
  r.has_directions = in.get_int("arkode.roots") != 0;
  const auto& d = in.get_ints("arkode.root_directions");
  r.directions = {static_cast<int>(d.at(0)), static_cast<int>(d.at(1))};
  return r;
}

} // namespace granudiff::arkode
