#include "src/io/packing_file.hpp"

#include "src/core/box.hpp"
#include "src/core/errors.hpp"
#include "src/core/version.hpp"
#include "src/io/hdf5_file.hpp"
#include "src/io/output_file.hpp"

#include <cmath>
#include <filesystem>
#include <sstream>

namespace granudiff {

namespace {
// A TOML value exactly (doubles to 17 digits).
void put(std::ostringstream& out, const toml::node& node) {
  if (auto v = node.value_exact<double>())
    out << *v;
  else if (auto v = node.value_exact<std::int64_t>())
    out << *v;
  else if (auto v = node.value_exact<bool>())
    out << (*v ? "true" : "false");
  else if (auto v = node.value_exact<std::string>())
    out << '"' << *v << '"';
  else if (const toml::array* a = node.as_array()) {
    out << "[";
    for (std::size_t k = 0; k < a->size(); ++k) {
      if (k) out << ",";
      put(out, (*a)[k]);
    }
    out << "]";
  }
}
} // namespace

std::string granudiff_version() {
  return std::string(version_number()) + " (" + git_revision() + ")";
}

std::string preparation_key(const toml::table& resolved) {
  std::ostringstream out;
  out.precision(17);
  const auto add = [&](const std::string& section, const std::string& name,
                       const toml::node& value) {
    out << section << "." << name << "=";
    put(out, value);
    out << ";";
  };
  for (const char* section : {"system", "contact", "prepare", "initial", "run"}) {
    const toml::table* t = resolved[section].as_table();
    if (!t) continue;
    for (auto&& [name, value] : *t) {
      const std::string key(name.str());
      const std::string s(section);
      if (s == "initial" && key != "placement" && key != "position") continue;
      if (s == "run" && key != "seed") continue;
      // Hertz, the law of every packing from before contact.normal existed, keeps their keys.
      if (s == "contact" && key == "normal" && value.value_or(std::string()) == "hertz") continue;
      add(s, key, value);
    }
  }
  return out.str();
}

namespace {
// The arrays of a /packing or /final group, by reference; velocity and omega null for a packing
// at rest. The pairs go to the file as int64 [P, 2] from their int32 memory (HDF5 converts), so
// no 16-byte-per-pair copy is made.
struct GroupArrays {
  const Eigen::Array2Xd& position;
  const Eigen::ArrayXd& radius;
  const std::vector<Pair>& pairs;
  const std::vector<double>& history;
  const Eigen::Array2Xd* velocity;
  const Eigen::ArrayXd* omega;
};

// The attributes a packing has of its preparation (the relaxed packing's pressure, contact
// number, force residual and largest overlap, the protocol's step counts and key): a run's final
// state has none of its own (README "Output": a run file's thermo averages are /summary's).
constexpr const char* kPreparationDoubles[] = {"pressure", "contact_number", "force_residual",
                                               "max_overlap"};
constexpr const char* kPreparationInts[] = {"compression_steps", "relaxation_steps"};

// `preparation`: a packing (/packing, /preparation) with the attributes above; else a run's
// /final, with only what is its state's own: n, box, phi, energy, seed, time and step.
void write_group(const io::Group& g, const PackingRecord& p, const GroupArrays& a,
                 bool preparation) {
  const hid_t id = g.id();
  h5::write_attribute(id, "n", static_cast<long long>(a.position.cols()));
  h5::write_attribute(id, "box", std::vector<double>{p.lx, p.ly});
  h5::write_attribute(id, "phi", p.phi);
  h5::write_attribute(id, "energy", p.energy);
  h5::write_attribute(id, "seed", p.seed);
  if (preparation) {
    const double doubles[] = {p.pressure, p.contact_number, p.force_residual, p.max_overlap};
    for (int k = 0; k < 4; ++k)
      h5::write_attribute(id, kPreparationDoubles[k], doubles[k]);
    h5::write_attribute(id, kPreparationInts[0], p.compression_steps);
    h5::write_attribute(id, kPreparationInts[1], p.relaxation_steps);
    h5::write_attribute(id, "preparation_key", p.preparation_key);
  }
  const hsize_t n = a.position.cols(), np = a.pairs.size();
  h5::write_dataset(id, "position", {n, 2}, a.position.data());
  h5::write_dataset(id, "radius", {n}, a.radius.data());
  static_assert(sizeof(Pair) == 2 * sizeof(std::int32_t), "pairs are [P, 2] int32 in memory");
  h5::write_dataset(id, "pairs", {np, 2}, reinterpret_cast<const std::int32_t*>(a.pairs.data()));
  h5::write_dataset(id, "history", {np}, a.history.data());
  if (a.velocity) {
    h5::write_dataset(id, "velocity", {n, 2}, a.velocity->data());
    h5::write_dataset(id, "omega", {n}, a.omega->data());
    h5::write_attribute(id, "time", p.time);
    h5::write_attribute(id, "step", p.step);
  }
}
} // namespace

void write_packing_group(const io::Group& g, const PackingRecord& p) {
  const bool moving = p.velocity.size() != 0;
  write_group(g, p,
              {p.position, p.radius, p.pairs, p.history, moving ? &p.velocity : nullptr,
               moving ? &p.omega : nullptr},
              true);
}

void write_final_group(const io::Group& g, const PackingRecord& attributes, const State& s,
                       const Eigen::ArrayXd& radius) {
  const bool history = s.history.size() == s.pairs.size();
  const std::vector<double> zeros(history ? 0 : s.pairs.size(), 0.0); // frictionless: no history
  write_group(
      g, attributes,
      {s.position, radius, s.pairs.list(), history ? s.history : zeros, &s.velocity, &s.omega},
      false);
}

void write_compression_log(const io::Group& g, const CompressionLog& log) {
  g.dataset("phi", log.phi);
  g.dataset("pressure", log.pressure);
  g.dataset("contact_number", log.contact_number);
  g.dataset("energy", log.energy);
  g.dataset("residual", log.residual);
  g.dataset("relaxation_steps",
            std::vector<long long>(log.relaxation_steps.begin(), log.relaxation_steps.end()));
}

void write_packing(const std::string& path, const PackingRecord& p, const CompressionLog& log,
                   const toml::table& resolved) {
  OutputFile out(path, "packing");
  out.write_parameters(resolved);
  write_packing_group(out.group("packing"), p);
  write_compression_log(out.group("compression"), log);
  out.finish();
}

namespace {
// `final`: a run file's /final, where the preparation's attributes are absent (files of
// schema_version 2 have them, copies of /summary or placeholders: read when present); in memory
// they are then NaN, 0 and "". A packing's /packing must have them.
PackingRecord read_group(hid_t id, bool final) {
  PackingRecord p;
  const long long n = h5::read_int_attribute(id, "n");
  const auto position = h5::read_doubles(id, "position");
  {
    hid_t attr = H5Aopen(id, "box", H5P_DEFAULT);
    if (attr < 0) throw std::runtime_error("no box");
    double b[2] = {0, 0};
    hid_t space = H5Aget_space(attr);
    const bool two = H5Sget_simple_extent_npoints(space) == 2;
    H5Sclose(space);
    const herr_t ok = two ? H5Aread(attr, H5T_NATIVE_DOUBLE, b) : -1;
    H5Aclose(attr);
    if (ok < 0) throw std::runtime_error("bad box");
    p.lx = b[0];
    p.ly = b[1];
  }
  if (position.shape != std::vector<hsize_t>{hsize_t(n), 2}) throw std::runtime_error("position");
  p.position = Eigen::Map<const Eigen::Array2Xd>(position.data.data(), 2, n);
  const auto radius = h5::read_doubles(id, "radius");
  if (radius.shape != std::vector<hsize_t>{hsize_t(n)}) throw std::runtime_error("radius");
  p.radius = Eigen::Map<const Eigen::ArrayXd>(radius.data.data(), n);
  const auto pairs = h5::read_ints(id, "pairs");
  const auto history = h5::read_doubles(id, "history");
  const hsize_t np = history.data.size();
  if (pairs.data.size() != 2 * np) throw std::runtime_error("pairs");
  for (hsize_t k = 0; k < np; ++k) {
    const long long i = pairs.data[2 * k], j = pairs.data[2 * k + 1];
    const bool sorted =
        k == 0 || p.pairs.back().i < i || (p.pairs.back().i == i && p.pairs.back().j < j);
    if (!(i >= 0 && i < j && j < n && sorted)) throw std::runtime_error("pair indices");
    p.pairs.push_back({static_cast<std::int32_t>(i), static_cast<std::int32_t>(j)});
  }
  p.history = history.data;
  p.phi = h5::read_double_attribute(id, "phi");
  p.energy = h5::read_double_attribute(id, "energy");
  p.seed = h5::read_int_attribute(id, "seed");
  const auto there = [&](const char* name) { return !final || H5Aexists(id, name) > 0; };
  double* doubles[] = {&p.pressure, &p.contact_number, &p.force_residual, &p.max_overlap};
  for (int k = 0; k < 4; ++k)
    *doubles[k] =
        there(kPreparationDoubles[k]) ? h5::read_double_attribute(id, kPreparationDoubles[k]) : NAN;
  long long* ints[] = {&p.compression_steps, &p.relaxation_steps};
  for (int k = 0; k < 2; ++k)
    *ints[k] = there(kPreparationInts[k]) ? h5::read_int_attribute(id, kPreparationInts[k]) : 0;
  p.preparation_key =
      there("preparation_key") ? h5::read_string_attribute(id, "preparation_key") : "";
  if (h5::exists(id, "velocity")) {
    const auto v = h5::read_doubles(id, "velocity");
    const auto w = h5::read_doubles(id, "omega");
    if (v.shape != position.shape || w.shape != radius.shape) throw std::runtime_error("velocity");
    p.velocity = Eigen::Map<const Eigen::Array2Xd>(v.data.data(), 2, n);
    p.omega = Eigen::Map<const Eigen::ArrayXd>(w.data.data(), n);
    p.time = h5::read_double_attribute(id, "time");
    p.step = h5::read_int_attribute(id, "step");
  }
  return p;
}

PackingRecord read_file(const std::string& path, const std::string& key, std::string* kind) {
  const std::string shown = "\"" + path + "\"";
  if (!std::filesystem::is_regular_file(path))
    throw InputError(key, shown, "no such file (make one with granudiff prepare)");
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); // errors are reported by h5::check
  PackingRecord p;
  try {
    if (H5Fis_hdf5(path.c_str()) <= 0) throw std::runtime_error("not HDF5");
    h5::Handle file = h5::open_file_readonly(path);
    std::string group = "packing";
    if (kind && !h5::exists(file.get(), "packing") && h5::exists(file.get(), "final"))
      group = "final";
    if (!h5::exists(file.get(), group))
      throw std::runtime_error(kind ? "no /packing or /final group" : "no /packing group");
    if (kind) *kind = group == "final" ? "run" : "packing";
    h5::Handle g = h5::open_group(file.get(), group);
    p = read_group(g.get(), group == "final");
    p.granudiff_version = h5::read_string_attribute(file.get(), "granudiff_version") + " (" +
                          h5::read_string_attribute(file.get(), "git_revision") + ")";
  } catch (const std::runtime_error& e) {
    throw InputError(key, shown,
                     std::string(kind ? "is not a packing (granudiff prepare) nor a run file "
                                        "with a final state ("
                                      : "is not a packing file written by granudiff prepare (") +
                         e.what() + ")");
  }
  if (!(p.lx > 0 && p.ly > 0) || !p.position.allFinite() || !(p.radius > 0).all())
    throw InputError(key, shown, "is not a valid packing (box, positions or radii)");
  return p;
}
} // namespace

PackingRecord read_packing(const std::string& path, const std::string& key) {
  return read_file(path, key, nullptr);
}

PackingRecord read_start(const std::string& path, std::string& kind, const std::string& key) {
  return read_file(path, key, &kind);
}

} // namespace granudiff

namespace granudiff {

void write_tiled_packing(const std::string& path, const PackingRecord& t, const std::string& source,
                         int ax, int by, long long source_n, const std::string& source_key) {
  OutputFile out(path, "packing");
  {
    h5::Handle src = h5::open_file_readonly(source);
    const io::Group root = out.root();
    for (const char* name : {"parameters", "compression"})
      if (h5::exists(src.get(), name))
        h5::check(H5Ocopy(src.get(), name, root.id(), name, H5P_DEFAULT, H5P_DEFAULT),
                  "copy group");
  }
  write_packing_group(out.group("packing"), t);
  const io::Group g = out.group("tiling");
  g.attribute("source", source);
  g.attribute("copies", std::vector<long long>{ax, by});
  g.attribute("source_n", source_n);
  g.attribute("source_preparation_key", source_key);
  out.finish();
}

bool recorded_periodic(const std::string& path) {
  h5::Handle file = h5::open_file_readonly(path);
  if (!h5::exists(file.get(), "parameters")) return true;
  h5::Handle g = h5::open_group(file.get(), "parameters");
  if (H5Aexists(g.get(), "system.periodic") <= 0) return true;
  return h5::read_int_attribute(g.get(), "system.periodic") != 0;
}

} // namespace granudiff
