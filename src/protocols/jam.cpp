#include "src/protocols/jam.hpp"

#include "src/core/errors.hpp"
#include "src/io/hdf5_file.hpp"
#include "src/io/run_writer.hpp"

#include <chrono>
#include <cmath>
#include <sstream>

namespace granudiff {

JamResult
measure_jamming(const Scene& scene,
                const std::function<void(std::uint64_t seed, const CompressionStep&)>& progress) {
  const auto start = std::chrono::steady_clock::now();
  const JamParams& j = scene.jam;
  JamResult out;
  for (std::int64_t k = 0; k < j.seeds; ++k) {
    Scene s = scene;
    s.seed = scene.seed + static_cast<std::uint64_t>(k);
    Packing packing(s);
    JamCurve curve;
    curve.seed = s.seed;
    bool jammed = false;
    compress(packing, j.phi_max, [&](const CompressionStep& step) {
      const PackingMeasures& m = step.measures;
      const double p = m.pressure / scene.kn;
      CompressionLog& l = curve.log;
      l.phi.push_back(m.phi);
      l.pressure.push_back(p);
      l.contact_number.push_back(m.contact_number);
      l.energy.push_back(m.energy);
      l.residual.push_back(m.residual);
      l.relaxation_steps.push_back(double(step.relax_steps));
      // Small packings jam and unjam again near the onset: phi_J starts the final jammed branch.
      if (p <= j.pressure_threshold) {
        jammed = false;
      } else if (!jammed) {
        jammed = true;
        curve.phi_J = m.phi;
        curve.z_J = m.contact_number;
      }
      if (progress) progress(s.seed, step);
      return p <= j.pressure_stop;
    });
    if (!jammed) {
      std::ostringstream what;
      what.precision(4);
      what << "no jamming below it: with seed " << s.seed
           << " P / Kn = " << curve.log.pressure.back()
           << " <= jam.pressure_threshold at phi = " << curve.log.phi.back()
           << "; raise jam.phi_max";
      std::ostringstream v;
      v << j.phi_max;
      throw InputError("jam.phi_max", v.str(), what.str());
    }
    out.curves.push_back(std::move(curve));
  }
  const double n = out.curves.size();
  for (const JamCurve& c : out.curves)
    out.phi_J_mean += c.phi_J / n;
  double var = 0;
  for (const JamCurve& c : out.curves)
    var += (c.phi_J - out.phi_J_mean) * (c.phi_J - out.phi_J_mean);
  out.phi_J_std = n > 1 ? std::sqrt(var / (n - 1)) : 0.0;
  out.phi_J_error = out.phi_J_std / std::sqrt(n);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

void write_jam(const std::string& path, const JamResult& r, const Scene& scene) {
  RunWriter writer(path);
  writer.write_parameters(scene.resolved);
  h5::write_attribute(writer.file(), "kind", std::string("jam"));
  {
    h5::Handle g = h5::create_group(writer.file(), "jam");
    const hid_t id = g.get();
    h5::write_attribute(id, "phi_J", r.phi_J_mean);
    h5::write_attribute(id, "phi_J_std", r.phi_J_std);
    h5::write_attribute(id, "phi_J_error", r.phi_J_error);
    h5::write_attribute(id, "seeds", static_cast<long long>(r.curves.size()));
    h5::write_attribute(id, "pressure_threshold", scene.jam.pressure_threshold);
    h5::write_attribute(id, "pressure_stop", scene.jam.pressure_stop);
    h5::write_attribute(id, "dphi", scene.prepare.dphi);
    h5::write_attribute(id, "wall_seconds", r.seconds);
    std::vector<double> phi_J, z_J;
    std::vector<long long> seeds;
    for (const JamCurve& c : r.curves)
      phi_J.push_back(c.phi_J), z_J.push_back(c.z_J), seeds.push_back((long long)c.seed);
    const hsize_t k = r.curves.size();
    h5::write_dataset(id, "phi_J", {k}, phi_J.data());
    h5::write_dataset(id, "z_J", {k}, z_J.data());
    h5::write_dataset(id, "seed", {k}, seeds.data());
    for (const JamCurve& c : r.curves) {
      h5::Handle s = h5::create_group(id, "seed_" + std::to_string(c.seed));
      const auto put = [&](const char* name, const std::vector<double>& v) {
        h5::write_dataset(s.get(), name, {v.size()}, v.data());
      };
      put("phi", c.log.phi);
      put("pressure", c.log.pressure);
      put("contact_number", c.log.contact_number);
      put("energy", c.log.energy);
      put("residual", c.log.residual);
      put("relaxation_steps", c.log.relaxation_steps);
    }
  }
  writer.finish();
}

} // namespace granudiff
