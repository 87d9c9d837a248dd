#include "src/scene/observer_params.hpp"

#include "src/core/errors.hpp"
#include "src/scene/key_catalogue.hpp"
#include "src/scene/reader.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace granudiff {

namespace {

const Key kObservers{"run.observers", std::vector<std::string>{"thermo"},
                     "the observers of production, each at most once (the names: README "
                     "\"Observers\"; []: none)"};

struct Registered {
  std::string name;
  ObserverSection::Read read;
  ObserverSection::Commands commands;
};

std::vector<Registered>& sections() {
  static std::vector<Registered> all;
  return all;
}

std::vector<std::string>& names() {
  static std::vector<std::string> all;
  return all;
}

} // namespace

ObserverSection::ObserverSection(std::string name, std::string description, Read read,
                                 Commands commands) {
  const SceneSection section(name, std::move(description));
  sections().push_back({std::move(name), read, commands});
}

ListableObservers::ListableObservers(std::vector<std::string> listable) {
  if (!names().empty()) throw std::logic_error("the listable observers are registered twice");
  names() = std::move(listable);
}

const std::vector<std::string>& observer_names() {
  return names();
}

std::vector<std::string> read_observers(Reader& in) {
  const std::vector<std::string> listed = in.strings(kObservers);
  std::string allowed;
  for (const std::string& n : observer_names())
    allowed += (allowed.empty() ? "" : ", ") + n;
  for (std::size_t k = 0; k < listed.size(); ++k) {
    const auto& all = observer_names();
    if (std::find(all.begin(), all.end(), listed[k]) == all.end())
      throw InputError(kObservers.name(), in.shown(kObservers),
                       "\"" + listed[k] + "\" is no observer: the names are " + allowed);
    if (std::find(listed.begin(), listed.begin() + k, listed[k]) != listed.begin() + k)
      throw InputError(kObservers.name(), in.shown(kObservers),
                       "lists \"" + listed[k] + "\" twice: each of " + allowed + " at most once");
  }
  return listed;
}

std::map<std::string, std::any> read_observer_sections(Reader& in, const ObserverContext& context,
                                                       bool run) {
  std::map<std::string, std::any> out;
  for (const Registered& s : sections())
    if (run || s.commands == ObserverSection::Commands::every)
      out.emplace(s.name, s.read(in, context));
  return out;
}

} // namespace granudiff
