#include "src/io/output_file.hpp"

#include "src/core/errors.hpp"
#include "src/core/threads.hpp"
#include "src/core/version.hpp"
#include "src/io/file_schema.hpp"

#include <Eigen/Core>
#include <H5Apublic.h>
#include <H5public.h>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

namespace granudiff {

namespace {
// 3: a run file writes each value once (README "Output"): no /run box and last_step, /summary
// final_time, /calibration Gamma, temperature and temperature_error, nor the preparation's
// attributes in /final. Files of version 2 are still read.
constexpr long long kSchemaVersion = 3;

std::string library_versions() {
  unsigned major, minor, release;
  H5get_libversion(&major, &minor, &release);
  return "hdf5 " + std::to_string(major) + "." + std::to_string(minor) + "." +
         std::to_string(release) + ", eigen " + std::to_string(EIGEN_WORLD_VERSION) + "." +
         std::to_string(EIGEN_MAJOR_VERSION) + "." + std::to_string(EIGEN_MINOR_VERSION) +
         ", sundials " + std::string(sundials_version()) + ", toml++ " +
         std::to_string(TOML_LIB_MAJOR) + "." + std::to_string(TOML_LIB_MINOR);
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
  if (!a->empty() && a->is_homogeneous(toml::node_type::string)) {
    // An array of names (run.observers): one string attribute, as TOML writes it.
    std::string text = "[";
    for (const toml::node& e : *a)
      text += (text.size() > 1 ? ", \"" : "\"") + *e.value<std::string>() + "\"";
    return h5::write_attribute(group, key, text + "]");
  }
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

void check_output_path(const std::string& path, const std::string& key) {
  namespace fs = std::filesystem;
  if (path.empty()) return;
  std::error_code ec;
  const fs::path out(path);
  if (fs::is_directory(out, ec))
    throw InputError(key, path, "is a directory: must name a file (FILE.h5)");
  const fs::path parent = out.parent_path().empty() ? fs::path(".") : out.parent_path();
  if (!fs::is_directory(parent, ec))
    throw InputError(key, path,
                     "its directory " + parent.string() + " does not exist: create it first");
}

OutputFile::OutputFile(std::string path, const std::string& kind)
    : path_(std::move(path)), partial_(path_ + ".partial") {
  check_output_path(path_);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); // errors are reported by h5::check
  file_ = h5::create_file(partial_);
  h5::write_attribute(file_.get(), "schema_version", kSchemaVersion);
  h5::write_attribute(file_.get(), "granudiff_version", std::string(version_number()));
  h5::write_attribute(file_.get(), "git_revision", std::string(git_revision()));
  h5::write_attribute(file_.get(), "library_versions", library_versions());
  h5::write_attribute(file_.get(), "build_target", std::string(build_target()));
  h5::write_attribute(file_.get(), "kind", kind);
  h5::write_attribute(file_.get(), "threads", static_cast<long long>(thread_count()));
  h5::write_attribute(file_.get(), "threads_reason", thread_reason());
}

OutputFile OutputFile::resume(std::string path, const std::string& checkpoint) {
  check_output_path(path);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  OutputFile out;
  out.path_ = std::move(path);
  out.partial_ = out.path_ + ".partial";
  std::filesystem::copy_file(checkpoint, out.partial_,
                             std::filesystem::copy_options::overwrite_existing);
  out.file_ = h5::open_file_readwrite(out.partial_);
  h5::delete_link(out.file_.get(), "checkpoint");
  // The layout of this build: the groups written at the run's end are its own.
  if (H5Aexists(out.file_.get(), "schema_version") > 0)
    H5Adelete(out.file_.get(), "schema_version");
  h5::write_attribute(out.file_.get(), "schema_version", kSchemaVersion);
  // The thread count of the resumed leg (the bits do not depend on it).
  if (H5Aexists(out.file_.get(), "threads") > 0) H5Adelete(out.file_.get(), "threads");
  h5::write_attribute(out.file_.get(), "threads", static_cast<long long>(thread_count()));
  if (H5Aexists(out.file_.get(), "threads_reason") > 0)
    H5Adelete(out.file_.get(), "threads_reason");
  h5::write_attribute(out.file_.get(), "threads_reason", thread_reason());
  return out;
}

OutputFile::~OutputFile() {
  if (finished_ || partial_.empty()) return;
  discard();
}

void OutputFile::discard() {
  file_.reset();
  std::remove(partial_.c_str());
  finished_ = true;
}

void OutputFile::write_parameters(const toml::table& resolved) {
  h5::Handle group = h5::create_group(file_.get(), "parameters");
  for (auto&& [section, node] : resolved)
    if (const toml::table* t = node.as_table())
      for (auto&& [name, value] : *t)
        write_value(group.get(), std::string(section.str()) + "." + std::string(name.str()), value);
}

io::Group OutputFile::root() const {
  return io::Group(h5::open_group(file_.get(), "/"));
}

io::Group OutputFile::group(const std::string& name) const {
  return io::Group(h5::open_or_create_group(file_.get(), name));
}

void OutputFile::write_counters(const std::map<std::string, double>& values) {
  for (const auto& [key, v] : values) {
    const auto slash = key.find('/');
    const io::Group g = group(key.substr(0, slash));
    if (v == std::floor(v) && std::abs(v) < 9e15) // a count: stored as an integer
      g.attribute(key.substr(slash + 1), (long long)v);
    else
      g.attribute(key.substr(slash + 1), v);
  }
}

void OutputFile::flush() {
  h5::flush(file_.get());
}

void OutputFile::finish() {
  // Every group and dataset gets its units and description (src/io/file_schema.hpp). An object
  // the table does not know is a bug of this program: the file is still completed (a finished
  // run is worth more than its labels), with the object marked undescribed and a warning.
  const std::vector<std::string> undescribed = describe_objects(file_.get());
  if (!undescribed.empty()) {
    std::string list;
    for (const std::string& p : undescribed)
      list += (list.empty() ? "" : ", ") + p;
    std::cerr << "granudiff: warning: " << path_ << ": no units and description for " << list
              << " (an entry is missing in src/io/file_schema.cpp; please report it)\n";
  }
  flush();
  file_.reset();
  std::filesystem::rename(partial_, path_);
  finished_ = true;
}

} // namespace granudiff
