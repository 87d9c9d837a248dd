#pragma once
// The steppers every verification test runs with: all registered ones, so that a new stepper
// is covered by the whole suite the moment it is registered.
#include "integrators/stepper.hpp"

#include <string>
#include <vector>

namespace granudiff::test {

inline const std::vector<std::string>& steppers_under_test() {
  return stepper_names();
}

} // namespace granudiff::test
