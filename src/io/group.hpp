#pragma once
// One group of an output file, as observers and protocols see it: attributes, datasets, growing
// series and subgroups, with no HDF5 in sight. Opening a name that exists opens it (a resumed run
// goes on writing into the groups it had).
#include "src/io/hdf5_file.hpp"

#include <memory>
#include <string>
#include <vector>

namespace granudiff::io {

// A dataset that grows along its first axis, one record at a time (a trajectory).
class Series {
public:
  Series(hid_t parent, const std::string& name, std::vector<hsize_t> record, bool integer = false)
      : data_(std::make_unique<h5::GrowingDataset>(parent, name, std::move(record), integer)) {}
  void append(const double* record) { data_->append(record); }
  void append(const std::int64_t* record) { data_->append(record); }
  std::size_t size() const { return data_->size(); }

private:
  std::unique_ptr<h5::GrowingDataset> data_;
};

class Group {
public:
  explicit Group(h5::Handle handle) : handle_(std::move(handle)) {}

  Group group(const std::string& name) const {
    return Group(h5::open_or_create_group(handle_.get(), name));
  }
  Series series(const std::string& name, std::vector<hsize_t> record) const {
    return Series(handle_.get(), name, std::move(record));
  }
  // A growing int64 dataset (counts, steps).
  Series count_series(const std::string& name, std::vector<hsize_t> record) const {
    return Series(handle_.get(), name, std::move(record), true);
  }
  void attribute(const std::string& name, double v) const {
    h5::write_attribute(handle_.get(), name, v);
  }
  void attribute(const std::string& name, long long v) const {
    h5::write_attribute(handle_.get(), name, v);
  }
  void attribute(const std::string& name, const std::string& v) const {
    h5::write_attribute(handle_.get(), name, v);
  }
  void attribute(const std::string& name, const std::vector<double>& v) const {
    h5::write_attribute(handle_.get(), name, v);
  }
  void attribute(const std::string& name, const std::vector<long long>& v) const {
    h5::write_attribute(handle_.get(), name, v);
  }
  // A dataset of the given shape (row-major); a 1-D one by default.
  void dataset(const std::string& name, const std::vector<double>& v,
               std::vector<hsize_t> shape = {}) const {
    if (shape.empty()) shape = {v.size()};
    h5::write_dataset(handle_.get(), name, shape, v.data());
  }
  void dataset(const std::string& name, const std::vector<long long>& v,
               std::vector<hsize_t> shape = {}) const {
    if (shape.empty()) shape = {v.size()};
    h5::write_dataset(handle_.get(), name, shape, v.data());
  }
  hid_t id() const { return handle_.get(); } // for the writers in src/io only

private:
  h5::Handle handle_;
};

} // namespace granudiff::io
