#pragma once
// Thin RAII over the HDF5 C API: handles close themselves, every call is checked.
#include <cstdint>
#include <hdf5.h>

#include <string>
#include <vector>

namespace granudiff::h5 {

class Handle {
public:
  Handle() = default;
  Handle(hid_t id, herr_t (*close)(hid_t), const char* what);
  Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  Handle& operator=(Handle&& o) noexcept;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { reset(); }
  void reset();
  hid_t get() const { return id_; }

private:
  hid_t id_ = -1;
  herr_t (*close_)(hid_t) = nullptr;
};

void check(herr_t status, const char* what);

Handle create_file(const std::string& path);
Handle open_file_readonly(const std::string& path);
Handle open_file_readwrite(const std::string& path);
// Flushes every buffer of the file to disk: the file on disk is then a complete HDF5 file.
void flush(hid_t file);
Handle create_group(hid_t parent, const std::string& name);
Handle open_group(hid_t parent, const std::string& name);
// Whether a link `name` (a group or dataset) exists directly under parent.
bool exists(hid_t parent, const std::string& name);
// The group `name` under parent, created if it does not exist.
Handle open_or_create_group(hid_t parent, const std::string& name);
// Names of the links directly under a group, in name order.
std::vector<std::string> members(hid_t group);
void delete_link(hid_t parent, const std::string& name);

// Attributes on any object.
void write_attribute(hid_t object, const std::string& name, double value);
void write_attribute(hid_t object, const std::string& name, long long value);
void write_attribute(hid_t object, const std::string& name, const std::string& value);
void write_attribute(hid_t object, const std::string& name, const std::vector<double>& values);
void write_attribute(hid_t object, const std::string& name, const std::vector<long long>& values);

// A fixed-size double dataset with the given shape.
void write_dataset(hid_t parent, const std::string& name, const std::vector<hsize_t>& shape,
                   const double* data);
// A fixed-size 64-bit integer dataset.
void write_dataset(hid_t parent, const std::string& name, const std::vector<hsize_t>& shape,
                   const long long* data);
void write_dataset(hid_t parent, const std::string& name, const std::vector<hsize_t>& shape,
                   const std::int64_t* data);
// The same 64-bit integer dataset, from 32-bit integers in memory (HDF5 converts, so the caller
// makes no 64-bit copy).
void write_dataset(hid_t parent, const std::string& name, const std::vector<hsize_t>& shape,
                   const std::int32_t* data);

// Readers (throw std::runtime_error on a missing object or a type HDF5 cannot convert).
struct DoubleArray {
  std::vector<hsize_t> shape;
  std::vector<double> data; // row-major
};
struct IntArray {
  std::vector<hsize_t> shape;
  std::vector<long long> data;
};
DoubleArray read_doubles(hid_t parent, const std::string& name);
IntArray read_ints(hid_t parent, const std::string& name);
double read_double_attribute(hid_t object, const std::string& name);
std::vector<double> read_doubles_attribute(hid_t object, const std::string& name);
long long read_int_attribute(hid_t object, const std::string& name);
std::string read_string_attribute(hid_t object, const std::string& name);

// A dataset that grows along its first axis, one record of shape `record` at a time: float64,
// or int64 for counts (`integer`; README "Output": counts are integers).
class GrowingDataset {
public:
  // Opens the dataset `name` when it exists (a resumed run goes on appending to it), else creates
  // it empty.
  GrowingDataset(hid_t parent, const std::string& name, std::vector<hsize_t> record,
                 bool integer = false);
  void append(const double* data);
  void append(const std::int64_t* data);
  hsize_t size() const { return count_; }

private:
  Handle dataset_;
  std::vector<hsize_t> record_;
  hsize_t count_ = 0;
  void append(const void* data, hid_t memory_type);
};

} // namespace granudiff::h5
