#pragma once
// What the parts of the ARKODE stepper share: the SUNDIALS context, the state vector and the
// ERKStep memory; the State and Model bound for the duration of a step (the callbacks read them);
// the error check that rethrows what a callback threw; and the State view of an N_Vector. The
// stepper (arkode_erk.cpp) and the contact-event handling (contact_roots.cpp) both work on it;
// it is ERKStep's user data.
#include "integrators/arkode/state_vector.hpp"
#include "integrators/stepper_options.hpp"
#include "models/model.hpp"

#include <arkode/arkode_erkstep.h>

#include <exception>
#include <memory>
#include <string>
#include <vector>

namespace granudiff::arkode {

struct MemoryFree {
  void operator()(void* m) const { ERKStepFree(&m); }
};
using Memory = std::unique_ptr<void, MemoryFree>;

struct ErkCore {
  // Declared first, destroyed last: every vector and the integrator memory refer to it.
  Context ctx;
  StateVector y;
  Memory mem;
  StepperOptions options;

  // Bound for the duration of step().
  State* state = nullptr;
  const Model* model = nullptr;

  State scratch;              // stage values that ARKODE keeps in its own vectors
  std::vector<double> events; // event function values (scratch)
  long resets = 0;            // ERKStepReset and ERKStepResize calls
  std::exception_ptr callback_error;
  std::string last_message;

  explicit ErkCore(const StepperOptions& o) : ctx(make_context()), options(o) {}

  // Throws for a failed SUNDIALS call (code < 0), first rethrowing what a callback threw.
  void check(int code, const char* function);

  // A State holding the values of y: the State itself when v wraps it (ARKODE's stage and
  // result vector), else the scratch State filled from ARKODE's own vector.
  const State& view(N_Vector v);

  // Runs a callback body; an exception is kept for check() and reported as a failure.
  template <class Body> int guarded(Body&& body) {
    try {
      body();
      return 0;
    } catch (...) {
      callback_error = std::current_exception();
      return -1; // unrecoverable
    }
  }

  // A time difference below rounding at time t (steps of dt).
  static double tiny_time(double t, double dt);

  static void error_fn(int, const char*, const char* function, char* message, void* data);
};

} // namespace granudiff::arkode
