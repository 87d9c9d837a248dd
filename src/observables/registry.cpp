#include "src/observables/registry.hpp"

#include "src/observables/collision_times.hpp"
#include "src/observables/displacement.hpp"
#include "src/observables/fields.hpp"
#include "src/observables/pdf.hpp"
#include "src/observables/thermo.hpp"
#include "src/observables/traces.hpp"
#include "src/observables/trajectory.hpp"

namespace granudiff {

namespace {

using Made = std::unique_ptr<Observer>;

// One row per observer, in the order they see each step and write their groups: its name (in
// run.observers and its output group), and how it is made from its parameters (null where its
// own keys switch it off); an observer with keys reads them itself (its ObserverSection), and
// its row takes them from ObserverParams::section.
struct Row {
  const char* name;
  bool chosen_by_list; // run.observers lists it; else its own keys alone decide
  Made (*make)(const ObserverParams&);
};

const Row kRows[] = {
    {"thermo", true,
     [](const ObserverParams& s) -> Made {
       return std::make_unique<ThermoObserver>(s.check_every);
     }},
    {"trajectory", false,
     [](const ObserverParams& s) -> Made {
       if (s.trajectory_every == 0) return nullptr;
       return std::make_unique<TrajectoryObserver>(s.trajectory_every);
     }},
    {"pdf", true,
     [](const ObserverParams& s) -> Made {
       const auto& p = s.section<PdfParams>("pdf");
       if (p.every == 0 || p.lags.empty()) return nullptr;
       return std::make_unique<PdfObserver>(p);
     }},
    {"traces", true,
     [](const ObserverParams& s) -> Made {
       const auto& p = s.section<TracesParams>("traces");
       if (p.every == 0) return nullptr;
       return std::make_unique<TracesObserver>(p);
     }},
    {"fields", true,
     [](const ObserverParams& s) -> Made {
       const auto& p = s.section<FieldsParams>("fields");
       if (p.intervals.empty()) return nullptr;
       return std::make_unique<FieldsObserver>(p);
     }},
    {"collision", false,
     [](const ObserverParams& s) -> Made {
       if (!s.collisions) return nullptr; // steppers locate events in two-disk scenes
       return std::make_unique<CollisionObserver>();
     }},
    {"displacement", true,
     [](const ObserverParams& s) -> Made {
       const auto& p = s.section<DisplacementParams>("displacement");
       if (p.every == 0) return nullptr;
       return std::make_unique<DisplacementObserver>(p);
     }},
};

} // namespace

std::vector<std::unique_ptr<Observer>> make_observers(const ObserverParams& s) {
  std::vector<std::unique_ptr<Observer>> out;
  for (const Row& row : kRows) {
    if (row.chosen_by_list && !s.listed(row.name)) continue;
    if (Made ob = row.make(s)) out.push_back(std::move(ob));
  }
  return out;
}

std::vector<std::string> listable_observers() {
  std::vector<std::string> out;
  for (const Row& row : kRows)
    if (row.chosen_by_list) out.push_back(row.name);
  return out;
}

namespace {
// What run.observers accepts (src/scene/observer_params.hpp): the rows above.
const ListableObservers kListable{listable_observers()};
} // namespace

} // namespace granudiff
