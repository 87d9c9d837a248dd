#pragma once
// Thermo observer (group /thermo): a time series of instantaneous readings every
// run.check_every steps of production, and the summary over its second half.
//   T = m <v^2> / 2 per disk, translational velocities only (the seed's definition; in 2D the
//       translational kinetic energy per disk);
//   P = (sum_i m_i v_i^2 + sum_contacts r_ij . F_ij) / (2 A), the 2D virial pressure, as its
//       kinetic and contact parts (absolute units; /thermo also has pressure / Kn);
//   z = 2 (touching pairs) / N, the mean contact number (rattlers included);
//   kinetic energy per disk (translation and spin), elastic energy per disk
//   (Model::elastic_energy, models/model.hpp).
// The contact part of P uses the step's own force evaluation (Stepper::end_forces), whose
// damping part is taken at the velocities that evaluation saw (each stepper's header says which).
// Summary: mean over the samples of the second half of production (steps after
// first + (last - first) / 2), standard error from 10 block averages (src/core/block_stats.hpp).
#include "src/core/block_stats.hpp"
#include "src/observables/observer.hpp"

namespace granudiff {

struct ThermoSample {
  double temperature;
  double pressure_kinetic;
  double pressure_contact;
  double contact_number;
};

ThermoSample measure_thermo(const State& state, const Model& model, const Forces& forces);

class ThermoObserver final : public Observer {
public:
  explicit ThermoObserver(std::int64_t every) : every_(every) {}
  std::string name() const override { return "thermo"; }
  bool wants(std::int64_t step) const override;
  bool needs_forces() const override { return true; }
  void begin(const ObserverInfo& info, const io::Group* group) override;
  void observe(const Sample& sample) override;
  void save(Archive& out) const override;
  void load(const Archive& in) override;
  void write(const io::Group& group) const override;
  void summary(ObserverSummary& into) const override { into.thermo = second_half(); }

  ThermoSummary second_half() const; // the summary: see above

private:
  std::int64_t every_;
  std::int64_t first_ = 0, last_ = 0;
  double kn_ = 1; // the law's stiffness, the unit of P / Kn
  // One entry per sample.
  std::vector<double> step_, time_, temperature_, p_kinetic_, p_contact_, z_, kinetic_, elastic_;
  // The series with their names in archives and in /thermo, for save, load and write.
  std::vector<std::pair<const char*, std::vector<double>*>> series();
  std::vector<std::pair<const char*, const std::vector<double>*>> series() const;
};

} // namespace granudiff
