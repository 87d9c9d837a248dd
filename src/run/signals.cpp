#include "src/run/signals.hpp"

#include <csignal>

namespace granudiff {

namespace {
volatile std::sig_atomic_t received = 0;
struct sigaction previous_int, previous_term;

void record(int signal) {
  received = signal;
}
} // namespace

SignalGuard::SignalGuard() {
  received = 0;
  struct sigaction action = {};
  action.sa_handler = record;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, &previous_int);
  sigaction(SIGTERM, &action, &previous_term);
}

SignalGuard::~SignalGuard() {
  sigaction(SIGINT, &previous_int, nullptr);
  sigaction(SIGTERM, &previous_term, nullptr);
}

int pending_signal() {
  return received;
}

} // namespace granudiff
