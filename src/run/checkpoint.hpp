#pragma once
// What a checkpoint holds of a run, as Archives (src/io/checkpoint_file.hpp writes them): the
// State, and the check that a checkpoint belongs to the scene being resumed.
#include "src/core/archive.hpp"
#include "src/core/state.hpp"

#include <functional>
#include <set>
#include <string>
#include <toml++/toml.h>

namespace granudiff {

// The state's checkpoint entries, an Archive at a time (one array each), so that a checkpoint
// writer holds one array's copy at a time (CheckpointWriter::write_part appends to the part's
// group); load_state reads them back from the part's Archive.
void save_state(const State& state, const std::function<void(const Archive&)>& sink);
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
