#pragma once
// Errors the user can fix: bad scene keys, bad values, impossible setups.
// The CLI prints what() on one line and exits with status 2.
#include <stdexcept>
#include <string>

namespace granudiff {

struct InputError : std::runtime_error {
  // key: the scene key ("contact.kn"); value: what was given; allowed: what would be accepted.
  InputError(const std::string& key, const std::string& value, const std::string& allowed)
      : std::runtime_error(key + " = " + value + ": " + allowed) {}
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

// A run that went numerically unstable: the CLI prints what() and exits with status 3.
struct UnstableRun : std::runtime_error {
  explicit UnstableRun(const std::string& what, double dt = 0)
      : std::runtime_error(what), suggested_dt(dt) {}
  double suggested_dt; // the integrator.dt the message suggests (0: none)
};

} // namespace granudiff
