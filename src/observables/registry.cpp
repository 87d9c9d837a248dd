#include "src/observables/registry.hpp"

#include "src/observables/collision_times.hpp"
#include "src/observables/displacement.hpp"
#include "src/observables/fields.hpp"
#include "src/observables/pdf.hpp"
#include "src/observables/thermo.hpp"
#include "src/observables/traces.hpp"
#include "src/observables/trajectory.hpp"

namespace granudiff {

// One line per observer.
std::vector<std::unique_ptr<Observer>> make_observers(const ObserverParams& s) {
  std::vector<std::unique_ptr<Observer>> out;
  out.push_back(std::make_unique<ThermoObserver>(s.check_every));
  if (s.trajectory_every > 0)
    out.push_back(std::make_unique<TrajectoryObserver>(s.trajectory_every));
  if (s.pdf.every > 0 && !s.pdf.lags.empty()) out.push_back(std::make_unique<PdfObserver>(s.pdf));
  if (s.traces.every > 0) out.push_back(std::make_unique<TracesObserver>(s.traces));
  if (!s.fields.intervals.empty()) out.push_back(std::make_unique<FieldsObserver>(s.fields));
  if (s.collisions)
    out.push_back(std::make_unique<CollisionObserver>()); // steppers locate events there
  if (s.displacement.every > 0)
    out.push_back(std::make_unique<DisplacementObserver>(s.displacement));
  return out;
}

} // namespace granudiff
