#pragma once
// The checkpoint file RUN.checkpoint.h5 beside a run's output RUN.h5.
//
// Layout: a copy of the run's partial output as it stood (so a resumed run appends to exactly
// what the interrupted one had written), plus the group /checkpoint:
//   attributes  kind = "granudiff checkpoint", checkpoint_version (1), scene (the resolved scene
//               as TOML text)
//   /checkpoint/<part>/<name>  one group per saved part (state, model, stepper, run,
//               calibration, observer.<name>), one dataset per Archive entry (float64 or int64)
// and, after the HDF5 data, a trailer "\ngranudiff-fnv1a64 " + 16 hex digits: the FNV-1a 64 hash
// of every byte before it (HDF5 ignores bytes past its end of allocation). Any truncation or
// changed byte fails it. Written atomically: PATH.tmp is written, hashed, synced to disk and
// renamed over PATH, so the previous checkpoint stays valid until the new one is complete.
#include "src/core/archive.hpp"
#include "src/io/hdf5_file.hpp"
#include "src/io/output_file.hpp"

#include <map>
#include <string>

namespace granudiff {

struct CheckpointContent {
  std::string scene; // resolved scene, TOML
  std::map<std::string, Archive> parts;
};

// The checkpoint path of an output path: RUN.h5 -> RUN.checkpoint.h5 (RUN -> RUN.checkpoint.h5).
std::string checkpoint_path(const std::string& output_path);

// Writes a checkpoint part by part, so that a caller holds one part at a time and not the whole
// content (at N = 1e6 the parts together are about as large as the run's state: holding them
// all doubled the peak memory of a run). PATH.tmp is made at construction (the output's partial
// copy and the /checkpoint attributes), each write_part adds one group, commit() hashes, syncs
// and renames it over PATH; a writer destroyed without commit() removes PATH.tmp.
class CheckpointWriter {
public:
  CheckpointWriter(const std::string& path, OutputFile& output, const std::string& scene);
  ~CheckpointWriter();
  CheckpointWriter(const CheckpointWriter&) = delete;
  CheckpointWriter& operator=(const CheckpointWriter&) = delete;
  // Adds the entries of `a` to the group of `part` (made at its first call).
  void write_part(const std::string& part, const Archive& a);
  void commit();

private:
  std::string path_, tmp_;
  h5::Handle file_, root_;
  bool committed_ = false;
};

// Reads and verifies a checkpoint. InputError naming --resume (exit 2) for a file whose trailer
// is missing or does not match (truncated, corrupted, foreign), that has no /checkpoint group,
// or another checkpoint_version.
CheckpointContent read_checkpoint(const std::string& path, const std::string& key = "--resume");

// Whether `path` is an HDF5 file with a /checkpoint group (no verification).
bool is_checkpoint_file(const std::string& path);

} // namespace granudiff
