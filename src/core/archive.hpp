#pragma once
// Named arrays that a component saves into a checkpoint and loads back bit for bit: a stepper's
// cached forces, the neighbour list's reference positions, an observer's accumulators, a
// protocol's progress. src/io/checkpoint_file.cpp writes one Archive as one HDF5 group, one
// dataset per name; nothing here knows about files.
#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace granudiff {

struct Archive {
  std::map<std::string, std::vector<double>> reals;
  std::map<std::string, std::vector<std::int64_t>> integers;

  void put_real(const std::string& name, double v) { reals[name] = {v}; }
  void put_int(const std::string& name, std::int64_t v) { integers[name] = {v}; }
  void put_reals(const std::string& name, std::vector<double> v) { reals[name] = std::move(v); }
  void put_ints(const std::string& name, std::vector<std::int64_t> v) {
    integers[name] = std::move(v);
  }
  // An Eigen array in its storage order (column-major: one column a disk).
  template <class Derived>
  void put_array(const std::string& name, const Eigen::DenseBase<Derived>& a) {
    const auto& d = a.derived();
    reals[name].assign(d.data(), d.data() + d.size());
  }

  bool has(const std::string& name) const { return reals.count(name) || integers.count(name); }

  const std::vector<double>& get_reals(const std::string& name) const {
    const auto it = reals.find(name);
    if (it == reals.end()) throw std::runtime_error("archive: no real array \"" + name + "\"");
    return it->second;
  }
  const std::vector<std::int64_t>& get_ints(const std::string& name) const {
    const auto it = integers.find(name);
    if (it == integers.end())
      throw std::runtime_error("archive: no integer array \"" + name + "\"");
    return it->second;
  }
  double get_real(const std::string& name) const { return one(get_reals(name), name); }
  std::int64_t get_int(const std::string& name) const { return one(get_ints(name), name); }
  // Into an Eigen array with `rows` rows (the column count follows from the size).
  template <class ArrayT> void get_array(const std::string& name, ArrayT& out, int rows = 1) const {
    const std::vector<double>& v = get_reals(name);
    if (rows <= 0 || v.size() % rows != 0)
      throw std::runtime_error("archive: array \"" + name + "\" has the wrong size");
    if constexpr (ArrayT::ColsAtCompileTime == 1)
      out.resize(static_cast<Eigen::Index>(v.size()));
    else
      out.resize(rows, static_cast<Eigen::Index>(v.size() / rows));
    std::copy(v.begin(), v.end(), out.data());
  }

private:
  template <class T> static T one(const std::vector<T>& v, const std::string& name) {
    if (v.size() != 1) throw std::runtime_error("archive: \"" + name + "\" is not a scalar");
    return v[0];
  }
};

} // namespace granudiff
