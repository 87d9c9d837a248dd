#include "src/io/hdf5_file.hpp"

#include <stdexcept>

namespace granudiff::h5 {

void check(herr_t status, const char* what) {
  if (status < 0) throw std::runtime_error(std::string("HDF5 error in ") + what);
}

Handle::Handle(hid_t id, herr_t (*close)(hid_t), const char* what) : id_(id), close_(close) {
  if (id < 0) throw std::runtime_error(std::string("HDF5 error in ") + what);
}

Handle& Handle::operator=(Handle&& o) noexcept {
  if (this != &o) {
    reset();
    id_ = o.id_;
    close_ = o.close_;
    o.id_ = -1;
  }
  return *this;
}

void Handle::reset() {
  if (id_ >= 0 && close_) close_(id_);
  id_ = -1;
}

Handle create_file(const std::string& path) {
  return Handle(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose,
                "H5Fcreate");
}

Handle open_file_readonly(const std::string& path) {
  return Handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "H5Fopen");
}

Handle open_file_readwrite(const std::string& path) {
  return Handle(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose, "H5Fopen");
}

void flush(hid_t file) {
  check(H5Fflush(file, H5F_SCOPE_GLOBAL), "H5Fflush");
}

Handle open_or_create_group(hid_t parent, const std::string& name) {
  return exists(parent, name) ? open_group(parent, name) : create_group(parent, name);
}

std::vector<std::string> members(hid_t group) {
  hsize_t count = 0;
  H5G_info_t info;
  check(H5Gget_info(group, &info), "H5Gget_info");
  count = info.nlinks;
  std::vector<std::string> out;
  for (hsize_t k = 0; k < count; ++k) {
    const ssize_t size =
        H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, k, nullptr, 0, H5P_DEFAULT);
    if (size < 0) throw std::runtime_error("HDF5 error in H5Lget_name_by_idx");
    std::string name(static_cast<std::size_t>(size) + 1, '\0');
    H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, k, name.data(), name.size(),
                       H5P_DEFAULT);
    name.resize(static_cast<std::size_t>(size));
    out.push_back(name);
  }
  return out;
}

void delete_link(hid_t parent, const std::string& name) {
  check(H5Ldelete(parent, name.c_str(), H5P_DEFAULT), "H5Ldelete");
}

Handle create_group(hid_t parent, const std::string& name) {
  return Handle(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
                "H5Gcreate2");
}

Handle open_group(hid_t parent, const std::string& name) {
  return Handle(H5Gopen2(parent, name.c_str(), H5P_DEFAULT), H5Gclose, "H5Gopen2");
}

bool exists(hid_t parent, const std::string& name) {
  return H5Lexists(parent, name.c_str(), H5P_DEFAULT) > 0;
}

namespace {
// Creates the attribute, replacing one of the same name.
void attribute(hid_t object, const std::string& name, hid_t type, hid_t space, const void* data) {
  if (H5Aexists(object, name.c_str()) > 0) check(H5Adelete(object, name.c_str()), "H5Adelete");
  Handle attr(H5Acreate2(object, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
              "H5Acreate2");
  check(H5Awrite(attr.get(), type, data), "H5Awrite");
}
} // namespace

void write_attribute(hid_t object, const std::string& name, double value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "H5Screate");
  attribute(object, name, H5T_NATIVE_DOUBLE, space.get(), &value);
}

void write_attribute(hid_t object, const std::string& name, long long value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "H5Screate");
  attribute(object, name, H5T_NATIVE_LLONG, space.get(), &value);
}

// A variable-length UTF-8 string, which h5py reads as str (a fixed-length one comes back as
// bytes).
void write_attribute(hid_t object, const std::string& name, const std::string& value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "H5Screate");
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose, "H5Tcopy");
  check(H5Tset_size(type.get(), H5T_VARIABLE), "H5Tset_size");
  check(H5Tset_cset(type.get(), H5T_CSET_UTF8), "H5Tset_cset");
  const char* text = value.c_str();
  attribute(object, name, type.get(), space.get(), &text);
}

void write_attribute(hid_t object, const std::string& name, const std::vector<double>& values) {
  const hsize_t n = values.size();
  Handle space(H5Screate_simple(1, &n, nullptr), H5Sclose, "H5Screate_simple");
  static const double none = 0; // HDF5 refuses a null buffer, even for no elements
  attribute(object, name, H5T_NATIVE_DOUBLE, space.get(), values.empty() ? &none : values.data());
}

void write_attribute(hid_t object, const std::string& name, const std::vector<long long>& values) {
  const hsize_t n = values.size();
  Handle space(H5Screate_simple(1, &n, nullptr), H5Sclose, "H5Screate_simple");
  static const long long none = 0;
  attribute(object, name, H5T_NATIVE_LLONG, space.get(), values.empty() ? &none : values.data());
}

namespace {
// One dataset of the given file type written from memory of the given type (HDF5 converts).
void write_typed(hid_t parent, const std::string& name, const std::vector<hsize_t>& shape,
                 hid_t file_type, hid_t memory_type, const void* data) {
  Handle space(H5Screate_simple(static_cast<int>(shape.size()), shape.data(), nullptr), H5Sclose,
               "H5Screate_simple");
  Handle set(H5Dcreate2(parent, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT,
                        H5P_DEFAULT),
             H5Dclose, "H5Dcreate2");
  check(H5Dwrite(set.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "H5Dwrite");
}
} // namespace

void write_dataset(hid_t parent, const std::string& name, const std::vector<hsize_t>& shape,
                   const double* data) {
  write_typed(parent, name, shape, H5T_NATIVE_DOUBLE, H5T_NATIVE_DOUBLE, data);
}

void write_dataset(hid_t parent, const std::string& name, const std::vector<hsize_t>& shape,
                   const long long* data) {
  write_typed(parent, name, shape, H5T_STD_I64LE, H5T_NATIVE_LLONG, data);
}

void write_dataset(hid_t parent, const std::string& name, const std::vector<hsize_t>& shape,
                   const std::int64_t* data) {
  write_typed(parent, name, shape, H5T_STD_I64LE, H5T_NATIVE_INT64, data);
}

void write_dataset(hid_t parent, const std::string& name, const std::vector<hsize_t>& shape,
                   const std::int32_t* data) {
  write_typed(parent, name, shape, H5T_STD_I64LE, H5T_NATIVE_INT32, data);
}

namespace {
template <class T>
std::vector<T> read_all(hid_t parent, const std::string& name, hid_t type,
                        std::vector<hsize_t>& shape) {
  Handle set(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), H5Dclose, ("H5Dopen2 " + name).c_str());
  Handle space(H5Dget_space(set.get()), H5Sclose, "H5Dget_space");
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) throw std::runtime_error("HDF5 error in H5Sget_simple_extent_ndims");
  shape.assign(rank, 0);
  check(H5Sget_simple_extent_dims(space.get(), shape.data(), nullptr), "H5Sget_simple_extent_dims");
  hsize_t count = 1;
  for (hsize_t d : shape)
    count *= d;
  std::vector<T> out(count);
  if (count) check(H5Dread(set.get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), "H5Dread");
  return out;
}

Handle open_attribute(hid_t object, const std::string& name) {
  return Handle(H5Aopen(object, name.c_str(), H5P_DEFAULT), H5Aclose, ("H5Aopen " + name).c_str());
}
} // namespace

DoubleArray read_doubles(hid_t parent, const std::string& name) {
  DoubleArray a;
  a.data = read_all<double>(parent, name, H5T_NATIVE_DOUBLE, a.shape);
  return a;
}

IntArray read_ints(hid_t parent, const std::string& name) {
  IntArray a;
  a.data = read_all<long long>(parent, name, H5T_NATIVE_LLONG, a.shape);
  return a;
}

double read_double_attribute(hid_t object, const std::string& name) {
  Handle attr = open_attribute(object, name);
  double v = 0;
  check(H5Aread(attr.get(), H5T_NATIVE_DOUBLE, &v), "H5Aread");
  return v;
}

std::vector<double> read_doubles_attribute(hid_t object, const std::string& name) {
  Handle attr = open_attribute(object, name);
  Handle space(H5Aget_space(attr.get()), H5Sclose, "H5Aget_space");
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  if (n < 0) throw std::runtime_error("HDF5 attribute " + name + ": no extent");
  std::vector<double> v(static_cast<std::size_t>(n));
  check(H5Aread(attr.get(), H5T_NATIVE_DOUBLE, v.data()), "H5Aread");
  return v;
}

long long read_int_attribute(hid_t object, const std::string& name) {
  Handle attr = open_attribute(object, name);
  long long v = 0;
  check(H5Aread(attr.get(), H5T_NATIVE_LLONG, &v), "H5Aread");
  return v;
}

std::string read_string_attribute(hid_t object, const std::string& name) {
  Handle attr = open_attribute(object, name);
  Handle type(H5Aget_type(attr.get()), H5Tclose, "H5Aget_type");
  if (H5Tget_class(type.get()) != H5T_STRING)
    throw std::runtime_error("HDF5 attribute " + name + " is not a string");
  if (H5Tis_variable_str(type.get()) > 0) {
    char* text = nullptr;
    check(H5Aread(attr.get(), type.get(), &text), "H5Aread");
    std::string v = text ? text : "";
    H5free_memory(text);
    return v;
  }
  // Fixed-length: files of earlier versions.
  std::string v(H5Tget_size(type.get()), '\0');
  check(H5Aread(attr.get(), type.get(), v.data()), "H5Aread");
  while (!v.empty() && v.back() == '\0')
    v.pop_back();
  return v;
}

GrowingDataset::GrowingDataset(hid_t parent, const std::string& name, std::vector<hsize_t> record,
                               bool integer)
    : record_(std::move(record)) {
  if (exists(parent, name)) {
    dataset_ = Handle(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), H5Dclose, "H5Dopen2");
    Handle space(H5Dget_space(dataset_.get()), H5Sclose, "H5Dget_space");
    std::vector<hsize_t> dims(record_.size() + 1);
    if (H5Sget_simple_extent_ndims(space.get()) != static_cast<int>(dims.size()))
      throw std::runtime_error("HDF5 dataset " + name + " has the wrong rank to append to");
    check(H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr),
          "H5Sget_simple_extent_dims");
    count_ = dims[0];
    return;
  }
  std::vector<hsize_t> dims{0}, maxdims{H5S_UNLIMITED}, chunk{1};
  hsize_t record_size = 1;
  for (hsize_t d : record_)
    dims.push_back(d), maxdims.push_back(d), chunk.push_back(d), record_size *= d;
  // Chunks of about 64 KiB or more along time.
  chunk[0] = std::max<hsize_t>(1, 8192 / std::max<hsize_t>(1, record_size));
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), maxdims.data()),
               H5Sclose, "H5Screate_simple");
  Handle props(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "H5Pcreate");
  check(H5Pset_chunk(props.get(), static_cast<int>(chunk.size()), chunk.data()), "H5Pset_chunk");
  dataset_ = Handle(H5Dcreate2(parent, name.c_str(), integer ? H5T_STD_I64LE : H5T_NATIVE_DOUBLE,
                               space.get(), H5P_DEFAULT, props.get(), H5P_DEFAULT),
                    H5Dclose, "H5Dcreate2");
}

void GrowingDataset::append(const double* data) {
  append(data, H5T_NATIVE_DOUBLE);
}

void GrowingDataset::append(const std::int64_t* data) {
  append(data, H5T_NATIVE_INT64);
}

void GrowingDataset::append(const void* data, hid_t memory_type) {
  std::vector<hsize_t> dims{count_ + 1}, start{count_}, count{1};
  for (hsize_t d : record_)
    dims.push_back(d), start.push_back(0), count.push_back(d);
  check(H5Dset_extent(dataset_.get(), dims.data()), "H5Dset_extent");
  Handle file_space(H5Dget_space(dataset_.get()), H5Sclose, "H5Dget_space");
  check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(),
                            nullptr),
        "H5Sselect_hyperslab");
  Handle memory_space(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr),
                      H5Sclose, "H5Screate_simple");
  check(H5Dwrite(dataset_.get(), memory_type, memory_space.get(), file_space.get(), H5P_DEFAULT,
                 data),
        "H5Dwrite");
  ++count_;
}

} // namespace granudiff::h5
