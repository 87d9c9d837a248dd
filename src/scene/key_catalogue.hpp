#pragma once
// The catalogue of scene keys: the sections of a scene in order, every declared key (src/scene/
// reader.hpp: Key) in listing order, `granudiff keys`, and the checks against it (unknown
// sections and keys, each message listing what is allowed). README "Scene keys".
#include <string>
#include <utility>
#include <vector>

#include <toml++/toml.h>

namespace granudiff {

// A section of another module (an observer's, src/observables/), declared at namespace scope in
// the file that declares its keys: constructing it registers the section, listed after the
// scene's own in declaration order.
class SceneSection {
public:
  SceneSection(std::string name, std::string description);
};

// All keys a scene may contain, as "section.key" (the declared keys, in listing order).
std::vector<std::string> scene_keys();
// The sections of a scene, in order, with one line on each.
const std::vector<std::pair<std::string, std::string>>& scene_sections();
// Every key by section with its default and meaning (`granudiff keys`), from the declarations.
std::string describe_scene_keys();

// Whether `section` is one of scene_sections().
bool is_scene_section(const std::string& section);
// The section names, "system, contact, ...", for messages.
std::string section_names();
// The keys of `section` in listing order, "n, radii, ...", for messages.
std::string allowed_in(const std::string& section);
// InputError for the first entry of `table` that is not a section, not a known section, or a key
// that no reader declared (the message lists the allowed sections or the section's keys).
void reject_unknown_keys(const toml::table& table);

} // namespace granudiff
