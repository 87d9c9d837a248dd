#pragma once
// One HDF5 output file of any kind (run, packing, jam curves), written as PATH.partial and
// renamed to PATH by finish(); a failure leaves nothing behind (the destructor removes the
// partial file). Every file starts with the provenance attributes on /: schema_version,
// granudiff_version, git_revision, library_versions, kind, and its /parameters group (every
// resolved scene key as an attribute "section.key"; arrays of more than 64 numbers as datasets).
// finish() writes `units` and `description` on every group and dataset from the one table of
// src/io/file_schema.hpp.
#include "src/io/group.hpp"
#include "src/io/hdf5_file.hpp"

#include <map>
#include <string>
#include <toml++/toml.h>

namespace granudiff {

class OutputFile {
public:
  // Creates PATH.partial; `kind` is written as the root attribute "kind".
  OutputFile(std::string path, const std::string& kind);
  // Continues PATH.partial from a copy of `checkpoint` (src/io/checkpoint_file.hpp), with the
  // checkpoint's own group removed: the file is then exactly what the interrupted run had
  // written when it took that checkpoint.
  static OutputFile resume(std::string path, const std::string& checkpoint);
  ~OutputFile();
  OutputFile(OutputFile&&) = default;
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  void write_parameters(const toml::table& resolved);
  io::Group root() const;
  io::Group group(const std::string& name) const; // opened or created
  // Values named "group/name", each written as attribute `name` of group `/group`.
  void write_counters(const std::map<std::string, double>& values);
  // Everything on disk: PATH.partial is then a complete HDF5 file (a checkpoint copies it).
  void flush();
  const std::string& path() const { return path_; }
  const std::string& partial_path() const { return partial_; }
  void finish();
  // Stop writing and remove the partial file now (an interrupted run: its checkpoint has it all).
  void discard();

private:
  OutputFile() = default;
  std::string path_, partial_;
  h5::Handle file_;
  bool finished_ = false;
};

// Refuses an output path that cannot be written: an existing directory, or a parent directory
// that does not exist (InputError naming `key`, before any work).
void check_output_path(const std::string& path, const std::string& key = "--out");

} // namespace granudiff
