#include "integrators/stepper.hpp"

#include <map>
#include <stdexcept>
#include <string>

namespace granudiff {

namespace {

struct Row {
  StepperTraits traits;
  StepperRow::Factory make;
};

// The rows the steppers' files registered, by kind.
std::map<StepperKind, Row>& rows() {
  static std::map<StepperKind, Row> all;
  return all;
}

const Row& row(StepperKind kind) {
  const auto it = rows().find(kind);
  if (it == rows().end())
    throw std::logic_error("stepper registry: no row for stepper " + stepper_name(kind));
  return it->second;
}

} // namespace

StepperRow::StepperRow(StepperKind kind, StepperTraits traits, Factory make) {
  if (!rows().emplace(kind, Row{std::move(traits), make}).second)
    throw std::logic_error("stepper registry: two rows for stepper " + stepper_name(kind));
}

std::unique_ptr<Stepper> make_stepper(const StepperOptions& o) {
  return row(o.stepper).make(o);
}

const StepperTraits& stepper_traits(StepperKind kind) {
  return row(kind).traits;
}

} // namespace granudiff
