#pragma once
// The Forces that the fixed-step steppers (verlet, baoab, gjf, heun, euler) cache from one step
// to the next: saving and loading it (Stepper::save / load), under names prefixed by the
// stepper's name, so that an archive of one stepper loaded into another is an error (a missing
// name) rather than a silent mix-up; and handing it out as Stepper::end_forces.
#include "models/model.hpp"
#include "src/core/archive.hpp"

#include <cstdint>
#include <string>

namespace granudiff {

// Everything a Forces holds except its history (committed into the State by then, so stale).
inline void save_forces(Archive& out, const std::string& prefix, const Forces& f) {
  out.put_array(prefix + "force", f.force);
  out.put_array(prefix + "torque", f.torque);
  out.put_reals(prefix + "slip_rate", f.slip_rate);
  out.put_real(prefix + "virial", f.virial);
  out.put_int(prefix + "contacts", f.contacts);
  out.put_real(prefix + "max_overlap", f.max_overlap);
}

inline void load_forces(const Archive& in, const std::string& prefix, Forces& f) {
  in.get_array(prefix + "force", f.force, 2);
  in.get_array(prefix + "torque", f.torque);
  f.slip_rate = in.get_reals(prefix + "slip_rate");
  f.virial = in.get_real(prefix + "virial");
  f.contacts = static_cast<int>(in.get_int(prefix + "contacts"));
  f.max_overlap = in.get_real(prefix + "max_overlap");
  f.history.clear();
}

// A fixed-step stepper's whole carried state: its cached evaluation, the step it belongs to and
// its evaluation count.
inline void save_cache(Archive& out, const std::string& prefix, const Forces& f,
                       std::int64_t primed_step, long evaluations) {
  save_forces(out, prefix, f);
  out.put_int(prefix + "primed_step", primed_step);
  out.put_int(prefix + "evaluations", evaluations);
}

inline void load_cache(const Archive& in, const std::string& prefix, Forces& f,
                       std::int64_t& primed_step, long& evaluations) {
  load_forces(in, prefix, f);
  primed_step = in.get_int(prefix + "primed_step");
  evaluations = static_cast<long>(in.get_int(prefix + "evaluations"));
}

// end_forces() from the cached evaluation when it belongs to the returned state (`valid`: made in
// the step that returned it), else (before the first step) one pure evaluation into `fresh`.
// The cached history was committed into the State (a swap), so it is copied back from there.
inline const Forces& cached_end_forces(bool valid, Forces& cached, Forces& fresh,
                                       const State& state, const Model& model) {
  if (valid && cached.force.cols() == state.size()) {
    cached.history = state.history;
    return cached;
  }
  model.evaluate(state, 0.0, fresh);
  return fresh;
}

} // namespace granudiff
