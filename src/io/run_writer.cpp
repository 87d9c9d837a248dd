#include "src/io/run_writer.hpp"

#include "src/core/errors.hpp"

#include <Eigen/Core>
#include <H5public.h>
#include <cstdio>
#include <filesystem>

namespace granudiff {

namespace {
constexpr long long kSchemaVersion = 1;

std::string library_versions() {
  unsigned major, minor, release;
  H5get_libversion(&major, &minor, &release);
  return "hdf5 " + std::to_string(major) + "." + std::to_string(minor) + "." +
         std::to_string(release) + ", eigen " + std::to_string(EIGEN_WORLD_VERSION) + "." +
         std::to_string(EIGEN_MAJOR_VERSION) + "." + std::to_string(EIGEN_MINOR_VERSION) +
         ", sundials " SUNDIALS_VERSION_STRING ", toml++ " + std::to_string(TOML_LIB_MAJOR) + "." +
         std::to_string(TOML_LIB_MINOR);
}

// One scene value as an attribute (or a dataset when it is a long array).
void write_value(hid_t group, const std::string& key, const toml::node& node) {
  if (auto v = node.value_exact<double>()) return h5::write_attribute(group, key, *v);
  if (auto v = node.value_exact<std::int64_t>())
    return h5::write_attribute(group, key, (long long)*v);
  if (auto v = node.value_exact<bool>()) return h5::write_attribute(group, key, (long long)*v);
  if (auto v = node.value_exact<std::string>()) return h5::write_attribute(group, key, *v);
  const toml::array* a = node.as_array();
  if (!a) return;
  std::vector<double> flat;
  std::size_t width = 0;
  for (const toml::node& e : *a) {
    if (const toml::array* row = e.as_array()) {
      width = row->size();
      for (const toml::node& x : *row)
        flat.push_back(x.value<double>().value_or(0.0));
    } else {
      flat.push_back(e.value<double>().value_or(0.0));
    }
  }
  if (flat.size() <= 64 && width == 0) return h5::write_attribute(group, key, flat);
  std::vector<hsize_t> shape{a->size()};
  if (width) shape.push_back(width);
  h5::write_dataset(group, key, shape, flat.data());
}
} // namespace

RunWriter::RunWriter(std::string path) : path_(std::move(path)), partial_(path_ + ".partial") {
  const auto dir = std::filesystem::path(path_).parent_path();
  if (!dir.empty() && !std::filesystem::is_directory(dir))
    throw InputError("--out", path_, "its directory does not exist");
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); // errors are reported by h5::check
  file_ = h5::create_file(partial_);
  h5::write_attribute(file_.get(), "schema_version", kSchemaVersion);
  h5::write_attribute(file_.get(), "granudiff_version", std::string(GRANUDIFF_VERSION));
  h5::write_attribute(file_.get(), "git_revision", std::string(GRANUDIFF_GIT_REVISION));
  h5::write_attribute(file_.get(), "library_versions", library_versions());
}

RunWriter::~RunWriter() {
  if (finished_) return;
  time_.reset(), position_.reset(), velocity_.reset(), omega_.reset();
  file_.reset();
  std::remove(partial_.c_str());
}

void RunWriter::write_parameters(const toml::table& resolved) {
  h5::Handle group = h5::create_group(file_.get(), "parameters");
  for (auto&& [section, node] : resolved)
    if (const toml::table* t = node.as_table())
      for (auto&& [name, value] : *t)
        write_value(group.get(), std::string(section.str()) + "." + std::string(name.str()), value);
}

void RunWriter::append_frame(const State& state) {
  const hsize_t n = static_cast<hsize_t>(state.size());
  if (!time_) {
    h5::Handle group = h5::create_group(file_.get(), "trajectory");
    time_.emplace(group.get(), "time", std::vector<hsize_t>{});
    position_.emplace(group.get(), "position", std::vector<hsize_t>{n, 2});
    velocity_.emplace(group.get(), "velocity", std::vector<hsize_t>{n, 2});
    omega_.emplace(group.get(), "omega", std::vector<hsize_t>{n});
  }
  // Eigen's column-major 2 x N layout is exactly the row-major [N, 2] record.
  time_->append(&state.time);
  position_->append(state.position.data());
  velocity_->append(state.velocity.data());
  omega_->append(state.omega.data());
}

void RunWriter::write_summary(const std::map<std::string, double>& values) {
  h5::Handle group = h5::create_group(file_.get(), "summary");
  for (const auto& [k, v] : values)
    h5::write_attribute(group.get(), k, v);
}

void RunWriter::write_counters(const std::map<std::string, double>& values) {
  for (const auto& [key, v] : values) {
    const auto slash = key.find('/');
    const std::string group_name = key.substr(0, slash), name = key.substr(slash + 1);
    h5::Handle group = H5Lexists(file_.get(), group_name.c_str(), H5P_DEFAULT) > 0
                           ? h5::Handle(H5Gopen2(file_.get(), group_name.c_str(), H5P_DEFAULT),
                                        H5Gclose, "H5Gopen2")
                           : h5::create_group(file_.get(), group_name);
    h5::write_attribute(group.get(), name, v);
  }
}

void RunWriter::finish() {
  time_.reset(), position_.reset(), velocity_.reset(), omega_.reset();
  h5::check(H5Fflush(file_.get(), H5F_SCOPE_GLOBAL), "H5Fflush");
  file_.reset();
  std::filesystem::rename(partial_, path_);
  finished_ = true;
}

} // namespace granudiff
