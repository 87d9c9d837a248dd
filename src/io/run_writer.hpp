#pragma once
// One HDF5 file per run. Layout (README "Output"):
//   /                 attributes: schema_version, granudiff_version, git_revision, library versions
//   /parameters       every resolved scene key as an attribute named "section.key"
//                     (arrays of more than 64 numbers, such as initial.position, as datasets)
//   /trajectory/time [F], position [F, N, 2] (unwrapped), velocity [F, N, 2], omega [F, N]
//   /summary          attributes: measured T, pressure, contact number, timing
//   /integrator, ...  a stepper's own counters (Stepper::counters), e.g. ARKODE's step counts
// The file is written as PATH.partial and renamed to PATH by finish(); a run that fails leaves
// nothing behind (the destructor removes the partial file).
#include "src/io/hdf5_file.hpp"
#include "src/core/state.hpp"

#include <map>
#include <optional>
#include <string>
#include <toml++/toml.h>

namespace granudiff {

class RunWriter {
public:
  explicit RunWriter(std::string path);
  ~RunWriter();
  RunWriter(const RunWriter&) = delete;
  RunWriter& operator=(const RunWriter&) = delete;

  void write_parameters(const toml::table& resolved);
  void append_frame(const State& state);
  void write_summary(const std::map<std::string, double>& values);
  // Values named "group/name", each written as attribute `name` of group `/group`.
  void write_counters(const std::map<std::string, double>& values);
  void finish();
  // The open (partial) file, for writers of other layouts (src/io/packing_file.hpp).
  hid_t file() const { return file_.get(); }

private:
  std::string path_, partial_;
  h5::Handle file_;
  std::optional<h5::GrowingDataset> time_, position_, velocity_, omega_;
  bool finished_ = false;
};

} // namespace granudiff
