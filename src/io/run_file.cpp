#include "src/io/run_file.hpp"

#include "src/core/errors.hpp"
#include "src/io/hdf5_file.hpp"

#include <filesystem>

namespace granudiff {

void write_run_end(OutputFile& out, const RunFileEnd& e, const State& state,
                   const Eigen::ArrayXd& radius) {
  const io::Group summary = out.group("summary");
  summary.attribute("temperature", e.temperature.mean);
  summary.attribute("temperature_error", e.temperature.error);
  summary.attribute("pressure", e.pressure.mean);
  summary.attribute("pressure_error", e.pressure.error);
  summary.attribute("pressure_contact", e.pressure_contact);
  summary.attribute("pressure_over_kn", e.pressure_over_kn);
  summary.attribute("contact_number", e.contact_number);
  summary.attribute("neighbour_builds", (long long)e.neighbour_builds);
  summary.attribute("force_evaluations", (long long)e.force_evaluations);
  // Each value once (README "Output"): the box, the final time and step (production's last) are
  // /final's, the calibrated Gamma is /run's, the production T /summary's.
  const io::Group run = out.group("run");
  run.attribute("Gamma", e.Gamma);
  run.attribute("Gamma_source", e.Gamma_source);
  run.attribute("first_step", (long long)e.first_step);
  run.attribute("prepared_in_process", (long long)e.prepared_in_process);
  const io::Group timing = out.group("timing");
  timing.attribute("wall_seconds", e.prepare_seconds + e.calibration_seconds +
                                       e.equilibration_seconds + e.production_seconds);
  timing.attribute("prepare_seconds", e.prepare_seconds);
  timing.attribute("calibration_seconds", e.calibration_seconds);
  timing.attribute("equilibration_seconds", e.equilibration_seconds);
  timing.attribute("production_seconds", e.production_seconds);
  timing.attribute("particle_steps_per_second", e.particle_steps_per_second);
  out.write_counters(e.counters);
  if (!e.dt_change_step.empty()) {
    const io::Group g = out.group("resumes");
    g.dataset("step", e.dt_change_step);
    g.dataset("dt_before", e.dt_before);
    g.dataset("dt_after", e.dt_after);
    g.attribute("meaning", std::string("resumes that changed integrator.dt: the absolute step "
                                       "from which dt_after applies"));
  }
  if (e.calibration) {
    const CalibrationRecord& c = *e.calibration;
    const io::Group g = out.group("calibration");
    g.attribute("temperature_target", c.temperature_target);
    g.attribute("Gamma_initial", c.Gamma_initial);
    g.attribute("temperature_within_tolerance", (long long)c.temperature_within_tolerance);
    g.attribute("equilibration_temperature", c.equilibration_temperature.mean);
    g.attribute("equilibration_temperature_error", c.equilibration_temperature.error);
    g.attribute("equilibration_steps", (long long)c.equilibration_steps);
    g.attribute("equilibration_time", c.equilibration_time);
    g.attribute("rounds", (long long)c.rounds);
  }
  // The final state, so that a later run can start from this file (initial.from); its arrays
  // are written from the State itself (copies of them were the peak memory of a large run).
  write_final_group(out.group("final"), e.final_attributes, state, radius);
}

double read_calibrated_Gamma(const std::string& path, const std::string& key) {
  const std::string shown = "\"" + path + "\"";
  if (!std::filesystem::is_regular_file(path)) throw InputError(key, shown, "no such file");
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  try {
    if (H5Fis_hdf5(path.c_str()) <= 0) throw std::runtime_error("not HDF5");
    h5::Handle file = h5::open_file_readonly(path);
    if (!h5::exists(file.get(), "run")) throw std::runtime_error("no /run group");
    // /run Gamma is the frozen Gamma of production, with where it came from: the calibration
    // ("calibrated") or a continuation's Gamma_from file (a path). Files of schema_version 2
    // also copy it to /calibration Gamma, the same double (both were the kick strength the
    // calibration froze), so every run file is read here.
    h5::Handle g = h5::open_group(file.get(), "run");
    const std::string source = h5::read_string_attribute(g.get(), "Gamma_source");
    if (source == "scene")
      throw std::runtime_error("its /run Gamma_source is \"scene\": Gamma was the scene's");
    const double Gamma = h5::read_double_attribute(g.get(), "Gamma");
    if (!(Gamma >= 0)) throw std::runtime_error("bad Gamma");
    return Gamma;
  } catch (const std::runtime_error& e) {
    throw InputError(key, shown,
                     std::string("is not the run file of a calibrated run (") + e.what() + ")");
  }
}

} // namespace granudiff
