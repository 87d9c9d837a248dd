#include "src/protocols/compress.hpp"

#include "models/contact_geometry.hpp"
#include "models/make_model.hpp"
#include "src/core/box.hpp"
#include "src/core/errors.hpp"
#include "src/protocols/placement.hpp"
#include "src/protocols/reorder.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace granudiff {

namespace {

std::string show(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}
} // namespace

Packing::Packing(const PackingParams& params)
    : prepare_(params.prepare), seed_(params.model.seed), preparation_key_(params.preparation_key),
      disk_area_(params.model.disk_area()),
      // Relaxation is mechanical only: no background damping, no kicks.
      model_(make_model(params.model, Box{params.lx, params.ly, true}, false)), lx0_(params.lx),
      ly0_(params.ly), phi0_(disk_area_ / (params.lx * params.ly)) {
  state_.position = params.placement == "random"
                        ? place_randomly(model_->particles().radius, model_->box(), seed_)
                        : params.position;
  state_.velocity = Eigen::Array2Xd::Zero(2, params.model.n);
  state_.omega = Eigen::ArrayXd::Zero(params.model.n);
  model_->refresh_pairs(state_);
}

double Packing::phi() const {
  return disk_area_ / (box().lx * box().ly);
}

void Packing::scale_to(double phi) {
  // The box of area fraction phi, computed from the initial one so that no rounding drifts.
  const double lx = lx0_ * std::sqrt(phi0_ / phi);
  state_.position *= lx / box().lx;
  model_->set_box(Box{lx, ly0_ * std::sqrt(phi0_ / phi), true}); // the list is rebuilt on refresh
  model_->refresh_pairs(state_);                                 // carries every history over
}

FireResult Packing::relax() {
  FireOptions o;
  o.dt_start = prepare_.fire_dt;
  o.force_tolerance = prepare_.force_tolerance;
  o.max_steps = prepare_.max_relax_steps;
  const FireResult r = fire_relax(state_, *model_, o);
  if (!r.converged)
    throw InputError("prepare.max_relax_steps", std::to_string(o.max_steps),
                     "compression did not converge: at phi = " + show(phi()) +
                         " the largest net force is still " + show(r.residual) +
                         " > prepare.force_tolerance = " + show(o.force_tolerance) +
                         "; raise prepare.max_relax_steps or prepare.force_tolerance, or "
                         "lower system.phi");
  if (model_->take_peak_overlap().value > 0.2)
    throw UnstableRun(
        "unstable relaxation: an overlap above 0.2 (R_i + R_j) at phi = " + show(phi()) +
        "; reduce prepare.fire_dt (now " + show(o.dt_start) + ") or prepare.dphi");
  return r;
}

PackingMeasures Packing::measure() const {
  Forces f;
  model_->evaluate(state_, 0.0, f);
  PackingMeasures m;
  const double area = box().lx * box().ly;
  const double n = state_.size();
  m.phi = phi();
  m.pressure = f.virial / (2 * area);
  m.contact_number = 2.0 * f.contacts / n;
  m.residual = force_residual(f, *model_);
  m.max_overlap = f.max_overlap;
  const double energy = model_->elastic_energy(state_);
  m.energy = energy / n;
  return m;
}

PackingRecord Packing::record() const {
  PackingRecord p;
  const PackingMeasures m = measure();
  const int n = state_.size();
  p.lx = box().lx;
  p.ly = box().ly;
  p.position.resize(2, n);
  for (int i = 0; i < n; ++i) {
    p.position(0, i) = wrap(state_.position(0, i), p.lx);
    p.position(1, i) = wrap(state_.position(1, i), p.ly);
  }
  p.radius = model_->particles().radius;
  const auto& r = p.radius;
  const bool history = model_->has_history() && state_.history.size() == state_.pairs.size();
  for (std::size_t k = 0; k < state_.pairs.size(); ++k) {
    const Pair& q = state_.pairs[k];
    const double reach = r[q.i] + r[q.j];
    if (separation<true>(model_->box(), state_.position, q.i, q.j).r2() >= reach * reach) continue;
    p.pairs.push_back(q);
    p.history.push_back(history ? state_.history[k] : 0.0);
  }
  p.phi = m.phi;
  p.pressure = m.pressure;
  p.contact_number = m.contact_number;
  p.energy = m.energy;
  p.force_residual = m.residual;
  p.max_overlap = m.max_overlap;
  p.seed = static_cast<long long>(seed_);
  p.preparation_key = preparation_key_;
  return p;
}

void compress(Packing& packing, double phi_target,
              const std::function<bool(const CompressionStep&)>& on_step) {
  const PrepareParams& o = packing.prepare();
  CompressionStep step;
  step.relax_steps = packing.relax().steps;
  step.measures = packing.measure();
  if (!on_step(step)) return;
  // Coarse steps up to phi_fine, then phi_k = phi_fine + k dphi (multiples, not accumulated, so
  // no rounding drifts), the last step landing on the target.
  const double phi0 = packing.phi();
  int coarse = 0, fine = 0;
  while (packing.phi() < phi_target) {
    ++step.index;
    double phi = phi0 + (coarse + 1) * o.dphi_coarse;
    // A coarse step that lands on phi_fine up to rounding is taken (0.4 + 30 x 0.01 rounds to
    // just above 0.7 when the build fuses the multiply-add, to 0.7 when not).
    if (phi <= o.phi_fine * (1 + 1e-12)) {
      ++coarse;
    } else {
      const double base = std::max(phi0, std::min(o.phi_fine, phi0 + coarse * o.dphi_coarse));
      phi = base + (++fine) * o.dphi;
    }
    phi = std::min(phi, phi_target);
    packing.scale_to(phi);
    step.relax_steps = packing.relax().steps;
    step.measures = packing.measure();
    if (!on_step(step)) return;
    if (phi >= phi_target) break;
  }
}

} // namespace granudiff

namespace granudiff {

PreparedPacking prepare_packing(const PackingParams& params, double phi,
                                const std::function<void(const CompressionStep&)>& progress) {
  Packing packing(params);
  PreparedPacking out;
  long long relax_total = 0, steps = 0;
  compress(packing, phi, [&](const CompressionStep& s) {
    CompressionLog& l = out.log;
    l.phi.push_back(s.measures.phi);
    l.pressure.push_back(s.measures.pressure);
    l.contact_number.push_back(s.measures.contact_number);
    l.energy.push_back(s.measures.energy);
    l.residual.push_back(s.measures.residual);
    l.relaxation_steps.push_back(double(s.relax_steps));
    relax_total += s.relax_steps;
    steps = s.index;
    if (progress) progress(s);
    return true;
  });
  out.record = packing.record();
  // Curve order for cache locality (src/protocols/reorder.hpp); the measures are invariant.
  order_along_curve(out.record);
  out.record.compression_steps = steps;
  out.record.relaxation_steps = relax_total;
  return out;
}

} // namespace granudiff
