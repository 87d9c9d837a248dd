#include "src/io/run_file.hpp"

#include "src/core/errors.hpp"
#include "src/io/hdf5_file.hpp"

#include <filesystem>

namespace granudiff {

double read_calibrated_Gamma(const std::string& path, const std::string& key) {
  const std::string shown = "\"" + path + "\"";
  if (!std::filesystem::is_regular_file(path)) throw InputError(key, shown, "no such file");
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  try {
    if (H5Fis_hdf5(path.c_str()) <= 0) throw std::runtime_error("not HDF5");
    h5::Handle file = h5::open_file_readonly(path);
    if (!h5::exists(file.get(), "calibration")) throw std::runtime_error("no /calibration group");
    h5::Handle g = h5::open_group(file.get(), "calibration");
    const double Gamma = h5::read_double_attribute(g.get(), "Gamma");
    if (!(Gamma >= 0)) throw std::runtime_error("bad Gamma");
    return Gamma;
  } catch (const std::runtime_error& e) {
    throw InputError(key, shown,
                     std::string("is not the run file of a calibrated run (") + e.what() + ")");
  }
}

} // namespace granudiff
