#include "integrators/stepper.hpp"
#include "integrators/verlet_kick.hpp"
#include "src/input_error.hpp"

#include <functional>
#include <utility>

namespace granudiff {

namespace {
using Factory = std::function<std::unique_ptr<Stepper>(double)>;

// One row per stepper.
const std::vector<std::pair<std::string, Factory>>& registry() {
  static const std::vector<std::pair<std::string, Factory>> rows = {
      {"verlet", [](double dt) { return std::make_unique<VerletKick>(dt); }},
  };
  return rows;
}
} // namespace

const std::vector<std::string>& stepper_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const auto& row : registry()) out.push_back(row.first);
    return out;
  }();
  return names;
}

std::unique_ptr<Stepper> make_stepper(const std::string& name, double dt) {
  for (const auto& [key, factory] : registry())
    if (key == name) return factory(dt);
  std::string allowed;
  for (const auto& k : stepper_names()) allowed += (allowed.empty() ? "" : ", ") + k;
  throw InputError("integrator.stepper", "\"" + name + "\"", "must be one of " + allowed);
}

} // namespace granudiff
