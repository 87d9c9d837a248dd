#pragma once
// What the parts of the ARKODE stepper share: the SUNDIALS context, the state vector and the
// ERKStep memory (ERKStep's user data); the State and Model bound for the duration of a step,
// which the callbacks read; the error check that rethrows what a callback threw; and the State
// view of an N_Vector. The stepper (arkode_erk.cpp) derives from it; the contact-event handling
// (contact_roots.cpp) uses its public handles and is given the State and Model as arguments.
#include "integrators/arkode/state_vector.hpp"
#include "models/model.hpp"
#include "src/scene/stepper_params.hpp"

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

class ErkCore {
public:
  explicit ErkCore(const StepperOptions& o) : ctx(make_context()), options_(o) {}

  const StepperOptions& options() const { return options_; }
  void* memory() const { return mem.get(); } // ERKStep's memory (null before the first step)
  N_Vector vector() const { return y.get(); }

  // Throws for a failed SUNDIALS call (code < 0), first rethrowing what a callback threw.
  void check(int code, const char* function);

  // A State holding the values of y: the bound State itself when v wraps it (ARKODE's stage and
  // result vector), else a scratch State filled from ARKODE's own vector.
  const State& view(N_Vector v);

  // The bound Model's event functions at s (Model::event_functions), valid until the next call.
  const std::vector<double>& event_values(const State& s);

  // Runs a callback body; an exception is kept for check() and reported as a failure.
  template <class Body> int guarded(Body&& body) {
    try {
      body();
      return 0;
    } catch (...) {
      callback_error_ = std::current_exception();
      return -1; // unrecoverable
    }
  }

  // A time difference below rounding at time t (steps of dt).
  static double tiny_time(double t, double dt);

  static void error_fn(int, const char*, const char* function, char* message, void* data);

protected:
  // Declared first, destroyed last: every vector and the integrator memory refer to it.
  Context ctx;
  StateVector y;
  Memory mem;
  StepperOptions options_;

  // Bound for the duration of step().
  State* state = nullptr;
  const Model* model = nullptr;

  State scratch; // stage values that ARKODE keeps in its own vectors

private:
  std::vector<double> events_; // event function values (scratch)
  std::exception_ptr callback_error_;
  std::string last_message_;
};

} // namespace granudiff::arkode
