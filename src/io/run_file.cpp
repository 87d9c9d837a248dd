#include "src/io/run_file.hpp"

#include "src/core/errors.hpp"
#include "src/io/hdf5_file.hpp"

#include <cmath>
#include <filesystem>

namespace granudiff {

double read_calibrated_Gamma(const std::string& path, const std::string& key) {
  const std::string shown = "\"" + path + "\"";
  if (!std::filesystem::is_regular_file(path)) throw InputError(key, shown, "no such file");
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  try {
    if (H5Fis_hdf5(path.c_str()) <= 0) throw std::runtime_error("not HDF5");
    h5::Handle file = h5::open_file_readonly(path);
    double Gamma = NAN;
    if (h5::exists(file.get(), "calibration")) {
      h5::Handle g = h5::open_group(file.get(), "calibration");
      Gamma = h5::read_double_attribute(g.get(), "Gamma");
    } else if (h5::exists(file.get(), "run")) {
      // A continuation (agitation.Gamma_from) of a calibrated run: its frozen Gamma is the
      // calibration's, recorded with where it came from.
      h5::Handle g = h5::open_group(file.get(), "run");
      const std::string source = h5::read_string_attribute(g.get(), "Gamma_source");
      if (source == "scene")
        throw std::runtime_error("no /calibration group, and its Gamma was the scene's");
      Gamma = h5::read_double_attribute(g.get(), "Gamma");
    } else {
      throw std::runtime_error("no /calibration group");
    }
    if (!(Gamma >= 0)) throw std::runtime_error("bad Gamma");
    return Gamma;
  } catch (const std::runtime_error& e) {
    throw InputError(key, shown,
                     std::string("is not the run file of a calibrated run (") + e.what() + ")");
  }
}

} // namespace granudiff
