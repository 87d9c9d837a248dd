#include "src/scene/scene_edits.hpp"

#include "src/core/errors.hpp"
#include "src/scene/key_catalogue.hpp"
#include "src/scene/reader.hpp"

#include <utility>

namespace granudiff {

namespace {

void apply_set(toml::table& table, const std::string& assignment) {
  const auto eq = assignment.find('=');
  const std::string key = assignment.substr(0, eq);
  const auto dot = key.find('.');
  if (eq == std::string::npos || dot == std::string::npos || dot == 0 || dot + 1 == key.size() ||
      key.find('.', dot + 1) != std::string::npos)
    throw InputError("--set", assignment, "must be section.key=VALUE");
  const std::string text = assignment.substr(eq + 1);
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + text);
  } catch (const toml::parse_error&) {
    parsed = toml::table{{"v", text}}; // a bare word: take it as a string
  }
  auto [it, inserted] = table.insert(key_section(key), toml::table{});
  toml::table* section = it->second.as_table();
  if (!section) throw InputError(key_section(key), "(not a section)", "must be a [section]");
  section->insert_or_assign(key_name(key), std::move(*parsed.get("v")));
}

void apply_unset(toml::table& table, const std::string& key) {
  const auto dot = key.find('.');
  if (key.empty() || dot == 0 || (dot != std::string::npos && dot + 1 == key.size()) ||
      (dot != std::string::npos && key.find('.', dot + 1) != std::string::npos) ||
      key.find('=') != std::string::npos)
    throw InputError("--unset", key, "must be section.key (or a whole section)");
  if (dot == std::string::npos) {
    if (!is_scene_section(key))
      throw InputError("--unset", key, "unknown section; allowed: " + section_names());
    table.erase(key);
    return;
  }
  const std::string s = key_section(key);
  if (!is_scene_section(s))
    throw InputError("--unset", key, "unknown section; allowed: " + section_names());
  if (!find_declared_key(key))
    throw InputError("--unset", key, "unknown key; allowed in [" + s + "]: " + allowed_in(s));
  toml::table* section = table[s].as_table();
  if (!section) return;
  section->erase(key_name(key));
  // The keys that apply only with this one go with it (the calibration keys with
  // agitation.temperature): left alone they would be refused.
  for (const KeyInfo& k : declared_keys())
    if (k.with_key == key)
      if (toml::table* t = table[k.section()].as_table()) t->erase(k.key());
}

} // namespace

SceneEdits::SceneEdits(const std::vector<std::string>& sets) {
  for (const auto& s : sets)
    set(s);
}

SceneEdits::SceneEdits(std::initializer_list<std::string> sets) {
  for (const auto& s : sets)
    set(s);
}

SceneEdits& SceneEdits::set(std::string assignment) {
  list_.push_back({SceneEdit::set, std::move(assignment)});
  return *this;
}

SceneEdits& SceneEdits::unset(std::string key) {
  list_.push_back({SceneEdit::unset, std::move(key)});
  return *this;
}

void apply_edits(toml::table& table, const SceneEdits& edits) {
  for (const SceneEdit& e : edits.list()) {
    if (e.kind == SceneEdit::set)
      apply_set(table, e.text);
    else
      apply_unset(table, e.text);
  }
}

} // namespace granudiff
