#pragma once
// The packing file written by `granudiff prepare` and read by a run with initial.from.
// Layout (README "Packing file"):
//   /                  attributes: schema_version, granudiff_version, git_revision,
//                      library_versions, kind = "packing"
//   /parameters        the resolved preparation scene (as in a run file)
//   /packing           attributes: n, box [2], phi, pressure (contact virial, the packing is at
//                      rest), contact_number, energy (elastic, per disk), force_residual,
//                      max_overlap, seed, compression_steps, relaxation_steps,
//                      preparation_key; datasets:
//     position [N, 2]  folded into the box [0, Lx) x [0, Ly)
//     radius   [N]
//     pairs    [P, 2]  int64, the touching pairs (i < j), sorted
//     history  [P]     their tangential histories s (zeros in a frictionless preparation)
//   /compression       the protocol's log, one entry per compression step: phi, pressure,
//                      contact_number, energy, residual, relaxation_steps [K]
#include "src/core/state.hpp"
#include "src/io/group.hpp"

#include <Eigen/Core>
#include <string>
#include <toml++/toml.h>
#include <vector>

namespace granudiff {

struct PackingRecord {
  Eigen::Array2Xd position; // folded into the box (a packing); unwrapped (a run's final state)
  Eigen::ArrayXd radius;
  double lx = 0, ly = 0;
  std::vector<Pair> pairs;
  std::vector<double> history;
  double phi = 0, energy = 0;
  long long seed = 0;
  // Of the preparation: a packing's own; a run's final state (/final) has none of them, so a
  // record read from a run file has NaN, 0 and "" (copies in files of schema_version 2 aside).
  double pressure = 0, contact_number = 0, force_residual = 0, max_overlap = 0;
  long long compression_steps = 0, relaxation_steps = 0;
  // The preparation parameters as one string (system, contact, prepare keys and run.seed), so
  // that a cached packing can be recognised (granudiff prepare --reuse).
  std::string preparation_key;
  std::string granudiff_version; // of the program that wrote the file (read only)
  // A run's final state (/final of a run file) also has these; a packing is at rest at t = 0.
  Eigen::Array2Xd velocity; // empty: zeros
  Eigen::ArrayXd omega;
  double time = 0;
  long long step = 0;
};

struct CompressionLog {
  std::vector<double> phi, pressure, contact_number, energy, residual, relaxation_steps;
};

// Writes PATH (through PATH.partial, renamed when complete).
void write_packing(const std::string& path, const PackingRecord& packing, const CompressionLog& log,
                   const toml::table& resolved);
// The groups of a packing file, also written into run files: /packing (or a run's /final, with
// velocity, omega, time and step) and the compression log (/compression, or a run's
// /preparation when it prepared its packing in-process).
void write_packing_group(const io::Group& group, const PackingRecord& packing);
// A run's /final group straight from its state (no copy of its arrays: at large N the copies
// were the peak memory of a run): the state's own attributes box, phi, energy, seed, time and
// step from `attributes` (n from the state; the preparation's attributes above are not written,
// and the arrays of `attributes` not read); positions, velocities, spins, pairs and histories
// (zeros when the state keeps none) from `state`; radii from `radius`.
void write_final_group(const io::Group& group, const PackingRecord& attributes, const State& state,
                       const Eigen::ArrayXd& radius);
void write_compression_log(const io::Group& group, const CompressionLog& log);

// Reads a packing; a missing or malformed file is an InputError naming `key` (initial.from).
PackingRecord read_packing(const std::string& path, const std::string& key = "initial.from");
// Reads what a run can start from (initial.from): a packing (/packing), a run file (its final
// state /final; without the preparation's attributes, which are then NaN, 0 and "") or a
// checkpoint (the state it holds). `kind` is set to "packing", "run" or "checkpoint".
PackingRecord read_start(const std::string& path, std::string& kind,
                         const std::string& key = "initial.from");

// This program's version and git revision, as packing files record them ("0.1.0 (abc1234)").
std::string granudiff_version();

// The preparation key of a resolved scene: every system, contact and prepare key and run.seed,
// as "key=value;" in key order.
std::string preparation_key(const toml::table& resolved);

} // namespace granudiff

namespace granudiff {

// A tiled packing (granudiff tile, src/protocols/tile.hpp): /packing as above; /parameters and
// /compression copied from `source` (the base packing's preparation, where it has them); and the
// provenance /tiling, attributes source (path as given), copies [A, B], source_n,
// source_preparation_key.
void write_tiled_packing(const std::string& path, const PackingRecord& tiled,
                         const std::string& source, int copies_x, int copies_y, long long source_n,
                         const std::string& source_key);

// Whether the scene recorded in a packing or run file's /parameters was periodic
// (system.periodic; true when the file does not record it: packings are always periodic).
bool recorded_periodic(const std::string& path);

} // namespace granudiff
