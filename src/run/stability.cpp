#include "src/run/stability.hpp"

#include "integrators/stability_limits.hpp"
#include "models/contact_geometry.hpp"
#include "src/core/errors.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

namespace granudiff {

namespace {
constexpr double kUnstableOverlap = 0.2; // delta / (R_i + R_j) beyond which Hertz is meaningless

std::string show(double v, int digits = 4) {
  std::ostringstream s;
  s.precision(digits);
  s << v;
  return s.str();
}

// v rounded down to two significant digits (a dt to type).
double round_down(double v) {
  const double scale = std::pow(10.0, std::floor(std::log10(v)) - 1);
  return std::floor(v / scale) * scale;
}

// One listed pair as the message describes it.
struct PairView {
  int i = -1, j = -1;
  double overlap = 0;     // delta / (R_i + R_j), 0 when apart
  double vn = 0;          // relative normal speed |v_n|
  double impact = 0;      // v0 of the Hertz impact with this pair's energy of normal motion
  double max_overlap = 0; // delta_max(v0) / (R_i + R_j)
  double m_eff = 0;
};

// The listed pair with the largest Hertz overlap its normal motion leads to: the kinetic energy of
// the relative normal motion plus the elastic energy, (1/2) m_eff v0^2 = (1/2) m_eff v_n^2 +
// (2/5) Kn delta^{5/2}, read as an impact at v0 (integrators/stability_limits.hpp); the first such
// pair in list order. Within a class of pairs of the same m_eff and R_i + R_j (a pair of species
// of a mixture) that overlap grows with v0, so only a pair faster than every earlier pair of its
// class can be the one: the impact is solved for those alone (a few per class instead of one per
// pair, which cost 4% of a run at N = 2e5 checked every 100 steps), the same pair as solving it
// for every pair. More than kClasses classes (a polydisperse packing): the rest solved per pair.
PairView worst_pair(const Simulation& sim) {
  const State& s = sim.state;
  const Particles& p = sim.model->particles();
  struct Class {
    double m_eff, sum, fastest;
  };
  constexpr std::size_t kClasses = 16;
  std::vector<Class> classes;
  PairView worst;
  for (const Pair& q : s.pairs) {
    const Separation d = separation(sim.model->box(), s.position, q.i, q.j);
    const double sum = p.radius[q.i] + p.radius[q.j];
    ContactGeometry g = pair_geometry(d.dx, d.dy, d.r2(), sum);
    set_normal_rate(g, s.velocity(0, q.i) - s.velocity(0, q.j),
                    s.velocity(1, q.i) - s.velocity(1, q.j));
    const double vn = g.vn, delta = std::max(0.0, g.delta);
    const double m_eff = p.mass[q.i] * p.mass[q.j] / (p.mass[q.i] + p.mass[q.j]);
    const double v0 = sim.model->impact_speed(m_eff, vn, delta);
    auto c = std::find_if(classes.begin(), classes.end(),
                          [&](const Class& k) { return k.m_eff == m_eff && k.sum == sum; });
    if (c == classes.end() && classes.size() < kClasses) {
      classes.push_back({m_eff, sum, -1});
      c = classes.end() - 1;
    }
    if (c != classes.end()) {
      if (!(v0 > c->fastest)) continue; // (a NaN v0 gives no reach in the full solve either)
      c->fastest = v0;
    }
    const double reach = v0 > 0 ? sim.model->impact(m_eff, v0).max_overlap / sum : 0;
    if (reach > worst.max_overlap) worst = {q.i, q.j, delta / sum, std::abs(vn), v0, reach, m_eff};
  }
  return worst;
}

// The two fastest disks, as "disks 3 (speed 20.1) and 7 (speed 19.8)".
std::string fastest_disks(const State& s) {
  const Eigen::ArrayXd speed = s.velocity.colwise().norm().transpose();
  int a = -1, b = -1;
  for (int k = 0; k < speed.size(); ++k) {
    if (!std::isfinite(speed[k])) continue;
    if (a < 0 || speed[k] > speed[a]) {
      b = a, a = k;
    } else if (b < 0 || speed[k] > speed[b]) {
      b = k;
    }
  }
  if (a < 0) return "no disk with a finite speed";
  std::string out = "disk " + std::to_string(a) + " (speed " + show(speed[a]) + ")";
  if (b >= 0)
    out =
        "disks " + out.substr(5) + " and " + std::to_string(b) + " (speed " + show(speed[b]) + ")";
  return out;
}

std::string describe(const PairView& w) {
  return "disks " + std::to_string(w.i) + " and " + std::to_string(w.j) + " (overlap now " +
         show(w.overlap, 3) + " (R_i + R_j), relative normal speed " + show(w.vn) + ")";
}
} // namespace

double total_energy(const Simulation& sim) {
  const State& s = sim.state;
  const Particles& p = sim.model->particles();
  const double kinetic = 0.5 * (s.velocity.colwise().squaredNorm().transpose() * p.mass).sum();
  const double rotational = 0.5 * (s.omega.square() / p.inv_inertia).sum();
  return kinetic + rotational + sim.model->elastic_energy(s);
}

StabilityGuard::StabilityGuard(const Simulation& sim, double reference_energy)
    : conservative_(!sim.model->agitation()) { // no [agitation]: no damping, no kicks
  if (conservative_)
    reference_energy_ = reference_energy >= 0 ? reference_energy : total_energy(sim);
  note_speeds(sim);
}

void StabilityGuard::note_speeds(const Simulation& sim) {
  const double v = sim.state.velocity.colwise().norm().maxCoeff();
  if (std::isfinite(v)) fastest_ = std::max(fastest_, v);
  // A standing overlap delta is as stiff as the deepest point of an impact with delta_max = delta.
  const PairView w = worst_pair(sim);
  if (w.i >= 0 && std::isfinite(w.impact)) fastest_ = std::max(fastest_, 0.5 * w.impact);
}

void StabilityGuard::check(const Simulation& sim, std::int64_t step) {
  const State& s = sim.state;
  const double dt = sim.integrator.dt;
  const std::string stepper = stepper_name(sim.integrator.stepper);
  const double m_eff = 0.5 * sim.model->particles().mass.minCoeff();
  const double fraction = stepper_traits(sim.integrator.stepper).stability_limit;
  const std::string at = " by step " + std::to_string(step) + " (stepper " + stepper +
                         ", integrator.dt = " + show(dt, 10) + ")";

  // The dt to suggest: from the collision time at the largest relative speed seen.
  auto suggestion = [&](const std::string& cause) {
    const double v = 2 * fastest_;
    std::string text = cause;
    double suggest = 0.5 * dt;
    if (v > 0) {
      const ImpactScale impact = sim.model->impact(m_eff, v);
      const double tc = impact.collision_time;
      const double limit = fraction * impact.damping_factor * tc;
      suggest = std::min(suggest, round_down(kSuggestedFraction * limit));
      text += "; at the largest relative speed seen, " + show(v) +
              ", the Hertz collision time is t_c = " + show(tc) + " and " + stepper +
              " is stable up to about " + show(limit / tc, 3) + " t_c = " + show(limit);
    }
    return UnstableRun(text + ": use integrator.dt = " + show(suggest), suggest);
  };

  if (!s.position.allFinite() || !s.velocity.allFinite() || !s.omega.allFinite())
    throw suggestion("unstable run: non-finite positions or velocities" + at);

  const PeakOverlap peak = sim.model->take_peak_overlap();
  if (peak.value > kUnstableOverlap) {
    const PairView w = worst_pair(sim);
    // The pair that tripped, with the overlap it reached (a force evaluation since the last
    // check); its state now may differ.
    const std::string pair =
        peak.i >= 0 ? " of disks " + std::to_string(peak.i) + " and " + std::to_string(peak.j)
                    : std::string();
    const std::string what = "unstable run: overlap " + show(peak.value, 3) + " (R_i + R_j)" +
                             pair + ", met" + at + ", exceeds 0.2";
    // Whether the step resolves the hardest impact now (the stepper's limit at its speed).
    auto resolved = [&] {
      const ImpactScale impact = sim.model->impact(w.m_eff, w.impact);
      return dt <= fraction * impact.damping_factor * impact.collision_time;
    };
    if (w.i >= 0 && w.impact > 0 && resolved()) {
      // The step resolves this impact (the stepper's measured limit at its speed): the overlap is
      // the model's own, whatever the dt.
      const double deepest = std::max(peak.value, w.max_overlap);
      const double kn_needed = sim.model->stiffness_for_overlap(deepest, kUnstableOverlap);
      throw UnstableRun(what + "; the hardest impact now: " + describe(w) + " meet at a speed of " +
                        show(w.impact) +
                        ", whose undamped Hertz overlap delta_max = " + show(w.max_overlap, 3) +
                        " (R_i + R_j) is beyond the model: its contact cannot hold this impact at "
                        "any dt; raise contact.kn (above " +
                        show(kn_needed, 3) + ") or lower the speed");
    }
    throw suggestion(what +
                     (w.i >= 0 ? "; the hardest impact now: " + describe(w) : std::string()) +
                     ", fastest " + fastest_disks(s));
  }

  if (conservative_ && reference_energy_ > 0) {
    const double e = total_energy(sim);
    if (e > kEnergyGrowth * reference_energy_) {
      const PairView w = worst_pair(sim);
      throw suggestion(
          "unstable run: the total energy grew from " + show(reference_energy_) + " to " + show(e) +
          at + " in a scene without energy input (no [agitation]), fastest " + fastest_disks(s) +
          (w.i >= 0 && w.overlap > 0 ? ", deepest contact " + describe(w) : ""));
    }
  }
  note_speeds(sim);
}

void check_stable(const Simulation& sim, std::int64_t step) {
  StabilityGuard(sim).check(sim, step);
}

} // namespace granudiff
