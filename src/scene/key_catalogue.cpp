#include "src/scene/key_catalogue.hpp"

#include "src/core/errors.hpp"
#include "src/scene/reader.hpp"

#include <algorithm>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <tuple>

namespace granudiff {

namespace {

// The scene's own sections, in listing order; the sections of other modules (the observers')
// follow in declaration order (SceneSection).
std::vector<std::pair<std::string, std::string>>& sections() {
  static std::vector<std::pair<std::string, std::string>> all = {
      {"system", "the disks and their box"},
      {"contact", "the contact law"},
      {"agitation", "background damping and random kicks (section absent: neither)"},
      {"initial", "where the disks start"},
      {"integrator", "the stepper"},
      {"neighbours", "the Verlet list"},
      {"run", "steps, seed, output"},
      {"prepare", "quasistatic compression to system.phi"},
      {"jam", "the jamming point (granudiff jam)"},
  };
  return all;
}

std::size_t section_rank(const std::string& section) {
  const auto& all = sections();
  for (std::size_t k = 0; k < all.size(); ++k)
    if (all[k].first == section) return k;
  return all.size();
}

// The declared keys in listing order: by section; in a section the keys that always apply
// before conditional ones, the scene's own before other modules', then as declared.
std::vector<const KeyInfo*> ordered_keys() {
  const auto& all = declared_keys();
  std::vector<const KeyInfo*> out;
  for (const KeyInfo& k : all)
    out.push_back(&k);
  auto rank = [](const KeyInfo* k) {
    return std::make_tuple(section_rank(k->section()), !k->when.empty(),
                           k->file.rfind("src/scene/", 0) != 0, k->file);
  };
  std::stable_sort(out.begin(), out.end(),
                   [&](const KeyInfo* a, const KeyInfo* b) { return rank(a) < rank(b); });
  return out;
}

} // namespace

bool is_scene_section(const std::string& section) {
  return section_rank(section) != sections().size();
}

std::string allowed_in(const std::string& section) {
  std::string allowed;
  for (const KeyInfo* k : ordered_keys())
    if (k->section() == section) allowed += (allowed.empty() ? "" : ", ") + k->key();
  return allowed;
}

std::string section_names() {
  std::string out;
  for (const auto& [name, what] : sections())
    out += (out.empty() ? "" : ", ") + name;
  return out;
}

void reject_unknown_keys(const toml::table& table) {
  for (auto&& [section, node] : table) {
    const std::string s(section.str());
    const toml::table* t = node.as_table();
    if (!t)
      throw InputError(s, show_value(node), "unknown top-level key; a scene has only sections");
    if (!is_scene_section(s))
      throw InputError("[" + s + "]", "(section)", "unknown section; allowed: " + section_names());
    for (auto&& [name, value] : *t) {
      const std::string key = s + "." + std::string(name.str());
      if (!find_declared_key(key))
        throw InputError(key, show_value(value),
                         "unknown key; allowed in [" + s + "]: " + allowed_in(s));
    }
  }
}

std::vector<std::string> scene_keys() {
  std::vector<std::string> out;
  for (const KeyInfo* k : ordered_keys())
    out.push_back(k->name);
  return out;
}

const std::vector<std::pair<std::string, std::string>>& scene_sections() {
  return sections();
}

SceneSection::SceneSection(std::string name, std::string description) {
  if (is_scene_section(name)) throw std::logic_error("scene section declared twice: " + name);
  sections().emplace_back(std::move(name), std::move(description));
}

std::string describe_scene_keys() {
  const auto keys = ordered_keys();
  std::size_t name_width = 0, default_width = 0;
  for (const KeyInfo* k : keys) {
    name_width = std::max(name_width, k->key().size());
    default_width = std::max(default_width, k->default_text.size());
  }
  default_width = std::min<std::size_t>(default_width, 24);
  std::ostringstream out;
  out << "Scene keys (section.key, default, meaning); README \"Scene keys\" explains them.\n";
  for (const auto& [section, what] : sections()) {
    std::vector<std::string> files;
    for (const KeyInfo* k : keys)
      if (k->section() == section && std::find(files.begin(), files.end(), k->file) == files.end())
        files.push_back(k->file);
    std::string declared;
    for (const auto& f : files)
      declared += (declared.empty() ? "" : ", ") + f;
    // A condition shared by every key of the section is shown once, in its heading.
    std::optional<std::string> common;
    for (const KeyInfo* k : keys)
      if (k->section() == section) {
        if (!common)
          common = k->when;
        else if (*common != k->when)
          common = "";
      }
    const bool shared = common && !common->empty();
    out << "\n[" << section << "]  " << what << (shared ? " (only " + *common + ")" : "")
        << "  (declared in " << declared << ")\n";
    for (const KeyInfo* k : keys) {
      if (k->section() != section) continue;
      std::string line = "  " + k->key();
      line.resize(2 + name_width + 2, ' ');
      line += k->default_text;
      if (k->default_text.size() <= default_width)
        line.resize(2 + name_width + 2 + default_width + 2, ' ');
      else
        line += "  ";
      line += k->description;
      if (!k->when.empty() && !shared) line += " [only " + k->when + "]";
      out << line << "\n";
    }
  }
  return out.str();
}

} // namespace granudiff
