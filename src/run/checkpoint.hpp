#pragma once
// What a checkpoint holds of a run, as Archives (src/io/checkpoint_file.hpp writes them): the
// State, and the check that a checkpoint belongs to the scene being resumed.
#include "src/core/archive.hpp"
#include "src/core/state.hpp"

#include <set>
#include <string>
#include <toml++/toml.h>

namespace granudiff {

Archive save_state(const State& state);
State load_state(const Archive& archive);

// The resolved scene as TOML text (what a checkpoint records).
std::string scene_text(const toml::table& resolved);

// InputError naming --resume and the first key whose value differs, when the checkpoint's scene
// text is not that of `resolved`; the keys in `may_differ` ("integrator.dt") are not compared.
void require_same_scene(const std::string& checkpoint_scene, const toml::table& resolved,
                        const std::string& checkpoint_path,
                        const std::set<std::string>& may_differ = {});

// Whether a checkpoint's scene text holds "section.key" (false for text that cannot be read).
bool scene_has_key(const std::string& checkpoint_scene, const std::string& key);

// integrator.dt of a checkpoint's scene text.
double checkpoint_dt(const std::string& checkpoint_scene);

} // namespace granudiff
