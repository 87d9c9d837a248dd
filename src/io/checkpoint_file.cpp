#include "src/io/checkpoint_file.hpp"

#include "src/core/errors.hpp"
#include "src/io/hdf5_file.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <unistd.h>
#include <vector>

namespace granudiff {

namespace {
constexpr long long kVersion = 1;
const char* const kKind = "granudiff checkpoint";

struct Fnv {
  std::uint64_t h = 1469598103934665603ull;
  void add(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t k = 0; k < n; ++k)
      h = (h ^ p[k]) * 1099511628211ull;
  }
  void add(const std::string& s) {
    add(s.data(), s.size());
    add("\0", 1);
  }
};

// The trailer appended after the HDF5 data (HDF5 ignores bytes beyond its end of allocation):
// "\ngranudiff-fnv1a64 " and 16 hex digits of the FNV-1a hash of every byte before it.
const std::string kTrailer = "\ngranudiff-fnv1a64 ";
constexpr std::size_t kTrailerSize = 19 + 16;

std::string hex_of(std::uint64_t h) {
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

// The FNV-1a hash of the first `count` bytes of the open stream `in`, read in blocks of 1 MiB
// (a checkpoint at N = 1e6 is about 100 MB: reading it whole doubled the run's peak memory).
// False when the stream ends before `count` bytes.
bool hash_prefix(std::ifstream& in, std::uint64_t count, Fnv& f) {
  std::vector<char> block(1 << 20);
  while (count > 0) {
    const std::streamsize want =
        static_cast<std::streamsize>(std::min<std::uint64_t>(count, block.size()));
    if (!in.read(block.data(), want)) return false;
    f.add(block.data(), static_cast<std::size_t>(want));
    count -= static_cast<std::uint64_t>(want);
  }
  return true;
}

void append_trailer(const std::string& path) {
  Fnv f;
  {
    std::ifstream in(path, std::ios::binary);
    if (!in || !hash_prefix(in, std::filesystem::file_size(path), f))
      throw std::runtime_error("cannot read " + path + " to checksum it");
  }
  std::ofstream out(path, std::ios::binary | std::ios::app);
  out << kTrailer << hex_of(f.h);
  if (!out) throw std::runtime_error("cannot append the checksum to " + path);
}

// Whether the file ends with the trailer of its own bytes.
bool trailer_matches(const std::string& path) {
  std::error_code error;
  const std::uintmax_t size = std::filesystem::file_size(path, error);
  if (error || size < kTrailerSize) return false;
  const std::uint64_t body = size - kTrailerSize;
  std::ifstream in(path, std::ios::binary);
  Fnv f;
  if (!in || !hash_prefix(in, body, f)) return false;
  std::string trailer(kTrailerSize, '\0');
  if (!in.read(trailer.data(), kTrailerSize)) return false;
  return trailer.compare(0, kTrailer.size(), kTrailer) == 0 &&
         trailer.compare(kTrailer.size(), 16, hex_of(f.h)) == 0;
}

void sync_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) throw std::runtime_error("cannot open " + path + " to sync it");
  const int rc = ::fsync(fd);
  ::close(fd);
  if (rc != 0) throw std::runtime_error("fsync of " + path + " failed");
}
} // namespace

std::string checkpoint_path(const std::string& output_path) {
  const std::string ext = ".h5";
  std::string stem = output_path;
  if (stem.size() > ext.size() && stem.compare(stem.size() - ext.size(), ext.size(), ext) == 0)
    stem.resize(stem.size() - ext.size());
  return stem + ".checkpoint.h5";
}

CheckpointWriter::CheckpointWriter(const std::string& path, OutputFile& output,
                                   const std::string& scene)
    : path_(path), tmp_(path + ".tmp") {
  output.flush();
  std::filesystem::copy_file(output.partial_path(), tmp_,
                             std::filesystem::copy_options::overwrite_existing);
  file_ = h5::open_file_readwrite(tmp_);
  root_ = h5::create_group(file_.get(), "checkpoint");
  h5::write_attribute(root_.get(), "kind", std::string(kKind));
  h5::write_attribute(root_.get(), "checkpoint_version", kVersion);
  h5::write_attribute(root_.get(), "scene", scene);
}

CheckpointWriter::~CheckpointWriter() {
  if (committed_) return;
  root_.reset();
  file_.reset();
  std::error_code ignored;
  std::filesystem::remove(tmp_, ignored);
}

void CheckpointWriter::write_part(const std::string& part, const Archive& a) {
  h5::Handle g = h5::open_or_create_group(root_.get(), part);
  for (const auto& [name, v] : a.reals)
    h5::write_dataset(g.get(), name, {v.size()}, v.data());
  for (const auto& [name, v] : a.integers)
    h5::write_dataset(g.get(), name, {v.size()}, v.data());
}

void CheckpointWriter::commit() {
  h5::flush(file_.get());
  root_.reset();
  file_.reset();
  append_trailer(tmp_);
  sync_file(tmp_);
  std::filesystem::rename(tmp_, path_);
  committed_ = true;
}

bool is_checkpoint_file(const std::string& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  if (!std::filesystem::is_regular_file(path) || H5Fis_hdf5(path.c_str()) <= 0) return false;
  try {
    h5::Handle file = h5::open_file_readonly(path);
    return h5::exists(file.get(), "checkpoint");
  } catch (const std::exception&) {
    return false;
  }
}

CheckpointContent read_checkpoint(const std::string& path, const std::string& key) {
  const auto refuse = [&](const std::string& why) { return InputError(key, path, why); };
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  if (!trailer_matches(path))
    throw refuse("fails its checksum: truncated, corrupted or not a granudiff checkpoint "
                 "(delete it to start again)");
  if (H5Fis_hdf5(path.c_str()) <= 0) throw refuse("is not an HDF5 file");
  CheckpointContent c;
  try {
    h5::Handle file = h5::open_file_readonly(path);
    if (!h5::exists(file.get(), "checkpoint"))
      throw refuse("holds no /checkpoint group: not a granudiff checkpoint");
    h5::Handle root = h5::open_group(file.get(), "checkpoint");
    if (h5::read_string_attribute(root.get(), "kind") != kKind)
      throw refuse("is not a granudiff checkpoint");
    const long long version = h5::read_int_attribute(root.get(), "checkpoint_version");
    if (version != kVersion)
      throw refuse("has checkpoint_version " + std::to_string(version) + "; this granudiff reads " +
                   std::to_string(kVersion));
    c.scene = h5::read_string_attribute(root.get(), "scene");
    for (const std::string& part : h5::members(root.get())) {
      h5::Handle g = h5::open_group(root.get(), part);
      Archive& a = c.parts[part];
      for (const std::string& name : h5::members(g.get())) {
        h5::Handle set(H5Dopen2(g.get(), name.c_str(), H5P_DEFAULT), H5Dclose, "H5Dopen2");
        h5::Handle type(H5Dget_type(set.get()), H5Tclose, "H5Dget_type");
        if (H5Tget_class(type.get()) == H5T_INTEGER) {
          const auto v = h5::read_ints(g.get(), name).data;
          a.integers[name].assign(v.begin(), v.end());
        } else {
          a.reals[name] = h5::read_doubles(g.get(), name).data;
        }
      }
    }
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw refuse(std::string("cannot be read as a checkpoint (") + e.what() + ")");
  }
  return c;
}

} // namespace granudiff
