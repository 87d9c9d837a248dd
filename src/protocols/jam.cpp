#include "src/protocols/jam.hpp"

#include "src/core/block_stats.hpp"
#include "src/core/errors.hpp"

#include <chrono>
#include <cmath>
#include <sstream>

namespace granudiff {

JamResult
measure_jamming(const PackingParams& params, const JamParams& jam,
                const std::function<void(std::uint64_t seed, const CompressionStep&)>& progress) {
  const auto start = std::chrono::steady_clock::now();
  JamResult out;
  for (std::int64_t k = 0; k < jam.seeds; ++k) {
    PackingParams s = params;
    s.model.seed = params.model.seed + static_cast<std::uint64_t>(k);
    Packing packing(s);
    const double kn = packing.model().normal_stiffness();
    JamCurve curve;
    curve.seed = s.model.seed;
    bool jammed = false;
    compress(packing, jam.phi_max, [&](const CompressionStep& step) {
      const PackingMeasures& m = step.measures;
      const double p = m.pressure / kn;
      CompressionLog& l = curve.log;
      l.phi.push_back(m.phi);
      l.pressure.push_back(p);
      l.contact_number.push_back(m.contact_number);
      l.energy.push_back(m.energy);
      l.residual.push_back(m.residual);
      l.relaxation_steps.push_back(double(step.relax_steps));
      // Small packings jam and unjam again near the onset: phi_J starts the final jammed branch.
      if (p <= jam.pressure_threshold) {
        jammed = false;
      } else if (!jammed) {
        jammed = true;
        curve.phi_J = m.phi;
        curve.z_J = m.contact_number;
      }
      if (progress) progress(s.model.seed, step);
      return p <= jam.pressure_stop;
    });
    if (!jammed) {
      std::ostringstream what;
      what.precision(4);
      what << "no jamming below it: with seed " << s.model.seed
           << " P / Kn = " << curve.log.pressure.back()
           << " <= jam.pressure_threshold at phi = " << curve.log.phi.back()
           << "; raise jam.phi_max";
      std::ostringstream v;
      v << jam.phi_max;
      throw InputError("jam.phi_max", v.str(), what.str());
    }
    out.curves.push_back(std::move(curve));
  }
  std::vector<double> phi_J;
  for (const JamCurve& c : out.curves)
    phi_J.push_back(c.phi_J);
  const MeanError m = mean_error(phi_J);
  const double n = phi_J.size();
  out.phi_J_mean = m.mean;
  out.phi_J_error = n > 1 ? m.error : 0.0;
  out.phi_J_std = out.phi_J_error * std::sqrt(n); // the spread of single packings
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

} // namespace granudiff
