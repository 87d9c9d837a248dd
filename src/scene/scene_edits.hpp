#pragma once
// The --set and --unset options of the command line, applied to a scene's TOML table before it
// is read (src/scene/scene.hpp: parse_scene).
#include <initializer_list>
#include <string>
#include <vector>

#include <toml++/toml.h>

namespace granudiff {

// The --set and --unset options of the command line, in their order: each applies to the scene
// as read from the file and after the edits before it. set: "section.key=VALUE" (VALUE any TOML
// value; a bare word is taken as a string); unset: "section.key" removes that key, "section" the
// whole section (absent keys: nothing to do; unknown keys and sections are errors).
struct SceneEdit {
  enum Kind { set, unset } kind;
  std::string text;
};
class SceneEdits {
public:
  SceneEdits() = default;
  SceneEdits(const std::vector<std::string>& sets); // only --set, in order
  SceneEdits(std::initializer_list<std::string> sets);
  SceneEdits& set(std::string assignment);
  SceneEdits& unset(std::string key);
  const std::vector<SceneEdit>& list() const { return list_; }

private:
  std::vector<SceneEdit> list_;
};

// Applies the edits to `table` in their order. InputError for a malformed edit, an --unset of an
// unknown section or key (the message lists what is allowed), or a --set into a key that is not
// a section; unknown keys given by --set are refused when the scene is read.
void apply_edits(toml::table& table, const SceneEdits& edits);

} // namespace granudiff
