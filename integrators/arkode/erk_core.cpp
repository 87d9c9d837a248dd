#include "integrators/arkode/erk_core.hpp"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>

namespace granudiff::arkode {

namespace {
std::string flag_name(int code) {
  char* s = ERKStepGetReturnFlagName(code);
  std::string out = s ? s : "?";
  std::free(s);
  return out;
}
} // namespace

void ErkCore::check(int code, const char* function) {
  if (callback_error_) {
    std::exception_ptr e = callback_error_;
    callback_error_ = nullptr;
    std::rethrow_exception(e);
  }
  if (code < 0)
    throw std::runtime_error(std::string("ARKODE: ") + function + " failed with " +
                             flag_name(code) + " (" + std::to_string(code) + ")" +
                             (last_message_.empty() ? "" : ": " + last_message_));
}

const State& ErkCore::view(N_Vector v) {
  if (part(v, 0) == state->position.data()) return *state;
  const int n = state->size();
  scratch.position = Eigen::Map<const Eigen::Array2Xd>(part(v, 0), 2, n);
  scratch.velocity = Eigen::Map<const Eigen::Array2Xd>(part(v, 1), 2, n);
  scratch.omega = Eigen::Map<const Eigen::ArrayXd>(part(v, 2), n);
  if (!state->history.empty()) {
    const double* s = part(v, 3);
    scratch.history.assign(s, s + state->history.size());
  }
  return scratch;
}

const std::vector<double>& ErkCore::event_values(const State& s) {
  model->event_functions(s, events_);
  return events_;
}

double ErkCore::tiny_time(double t, double dt) {
  return 64 * std::numeric_limits<double>::epsilon() * (std::abs(t) + dt);
}

void ErkCore::error_fn(int, const char*, const char* function, char* message, void* data) {
  static_cast<ErkCore*>(data)->last_message_ = std::string(function) + ": " + message;
}

} // namespace granudiff::arkode
