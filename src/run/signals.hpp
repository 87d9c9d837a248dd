#pragma once
// SIGINT and SIGTERM during a run: the handler only records the signal; the run loop polls it
// after every step, writes a checkpoint and stops (src/run/run_scene.cpp). Exit status 128 + the
// signal number (130 for SIGINT, 143 for SIGTERM), as shells report a process the signal killed.
#include <stdexcept>
#include <string>

namespace granudiff {

// Installs the handlers for its lifetime (the previous ones come back after).
class SignalGuard {
public:
  SignalGuard();
  ~SignalGuard();
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;
};

// The signal received since the guard was installed, or 0.
int pending_signal();

// Thrown by the run loop once it has stopped for a signal.
struct Interrupted : std::runtime_error {
  Interrupted(int signal, const std::string& message)
      : std::runtime_error(message), signal(signal) {}
  int signal;
};

} // namespace granudiff
