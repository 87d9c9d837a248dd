#include "src/io/jam_file.hpp"

#include "src/io/output_file.hpp"

namespace granudiff {

void write_jam(const std::string& path, const JamResult& r, const JamParams& jam, double dphi,
               const toml::table& resolved) {
  OutputFile out(path, "jam");
  out.write_parameters(resolved);
  {
    const io::Group g = out.group("jam");
    const hid_t id = g.id();
    h5::write_attribute(id, "phi_J", r.phi_J_mean);
    h5::write_attribute(id, "phi_J_std", r.phi_J_std);
    h5::write_attribute(id, "phi_J_error", r.phi_J_error);
    h5::write_attribute(id, "seeds", static_cast<long long>(r.curves.size()));
    h5::write_attribute(id, "pressure_threshold", jam.pressure_threshold);
    h5::write_attribute(id, "pressure_stop", jam.pressure_stop);
    h5::write_attribute(id, "dphi", dphi);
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
      const std::vector<long long> relax(c.log.relaxation_steps.begin(),
                                         c.log.relaxation_steps.end());
      h5::write_dataset(s.get(), "relaxation_steps", {relax.size()}, relax.data());
    }
  }
  out.finish();
}

} // namespace granudiff
