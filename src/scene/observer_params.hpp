#pragma once
// What the scene holds of the observers: run.observers, and the observers' own sections
// ([displacement], [pdf], ...). Each observer's file (src/observables/) declares its keys and
// registers its section's reader (ObserverSection); the scene calls every registered reader
// while it is parsed, so a bad key stops a run before anything is written, and keeps what each
// returns for the observer's factory (src/observables/registry.cpp). The names run.observers may
// list are the registry's (ListableObservers). README "Observers".
#include <any>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace granudiff {

class Reader;

// What a section reader may know besides its own keys.
struct ObserverContext {
  std::int64_t check_every = 100; // run.check_every: the default sampling interval
};

// An observer's section, declared at namespace scope in the observer's .cpp beside its keys:
// its name, one line for `granudiff keys`, and its reader, which validates the keys (InputError
// naming the key otherwise) and returns the observer's parameters. Read for `granudiff run`
// only, or for every command (its keys are then also recorded in packing and jam files).
class ObserverSection {
public:
  using Read = std::any (*)(Reader& in, const ObserverContext& context);
  enum class Commands { run, every };
  ObserverSection(std::string name, std::string description, Read read,
                  Commands commands = Commands::run);
};

// The names run.observers may list, in the registry's order; registered once, by the registry.
class ListableObservers {
public:
  explicit ListableObservers(std::vector<std::string> names);
};
const std::vector<std::string>& observer_names();

// Which observers a run's production stage has, and their parameters (the registry's input).
// A listed observer whose own interval key is 0 (pdf.every = 0, ...) is still off.
struct ObserverParams {
  std::vector<std::string> observers; // run.observers
  bool listed(const std::string& name) const {
    for (const std::string& o : observers)
      if (o == name) return true;
    return false;
  }
  std::int64_t check_every = 100;    // /thermo: every run.check_every steps
  std::int64_t trajectory_every = 0; // /trajectory: every run.trajectory_every steps (0: none)
  bool collisions = false;           // /collisions: the two-disk scenes' contact events
  std::map<std::string, std::any> sections; // by section: what its reader returned
  // The parameters of section `name`, of the type its reader returns.
  template <class Params> const Params& section(const std::string& name) const {
    return std::any_cast<const Params&>(sections.at(name));
  }
};

// run.observers: the observers of production, each name at most once ([] none; absent:
// ["thermo"]). InputError naming the key, the value and the allowed names otherwise.
std::vector<std::string> read_observers(Reader& in);

// Every registered section's parameters: the sections of every command, and with `run` those of
// the run too; defaults are recorded.
std::map<std::string, std::any> read_observer_sections(Reader& in, const ObserverContext& context,
                                                       bool run);

} // namespace granudiff
