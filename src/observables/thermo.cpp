#include "src/observables/thermo.hpp"

#include "src/io/file_schema.hpp"

namespace granudiff {

namespace {

// The description of /thermo (src/io/file_schema.hpp).
const FileSchemaEntries kSchema{[](const FileSchemaEntries::Add& add) {
  using namespace schema_units;
  add("/thermo", kGroup,
      "thermo series, one sample every run.check_every absolute steps of production");
  add("/thermo/step", "steps", "absolute step of each sample");
  add("/thermo/time", "time", "simulated time of each sample");
  add("/thermo/temperature", kEnergy, "T = sum m v^2 / (2 N), translation");
  add("/thermo/pressure", kPressure, "pressure: kinetic + contact virial, per unit area");
  add("/thermo/pressure_over_kn", kReducedPressure, "pressure / Kn");
  add("/thermo/pressure_contact", kPressure, "contact (virial) part of the pressure");
  add("/thermo/contact_number", "1", "contacts per disk, 2 x touching pairs / N");
  add("/thermo/kinetic_energy", kEnergy, "kinetic energy per disk, translation and spin");
  add("/thermo/elastic_energy", kEnergy, "elastic energy per disk, Hertz + Mindlin");
}};

} // namespace

ThermoSample measure_thermo(const State& state, const Model& model, const Forces& forces) {
  const Particles& p = model.particles();
  const double n = state.size();
  const double mv2 = (state.velocity.colwise().squaredNorm() * p.mass.transpose()).sum();
  const double area = model.box().lx * model.box().ly;
  return {0.5 * mv2 / n, mv2 / (2 * area), forces.virial / (2 * area), 2.0 * forces.contacts / n};
}

bool ThermoObserver::wants(std::int64_t step) const {
  return step > first_ && step % every_ == 0;
}

void ThermoObserver::begin(const ObserverInfo& info, const io::Group*) {
  first_ = info.first_step;
  last_ = info.last_step;
  kn_ = info.model.normal_stiffness();
}

void ThermoObserver::observe(const Sample& s) {
  const ThermoSample t = measure_thermo(s.state, s.model, *s.forces);
  const Particles& p = s.model.particles();
  const double n = s.state.size();
  const double spin = (s.state.omega.square() * p.mass * p.radius.square()).sum() / 4; // I w^2/2
  step_.push_back(double(s.state.step));
  time_.push_back(s.state.time);
  temperature_.push_back(t.temperature);
  p_kinetic_.push_back(t.pressure_kinetic);
  p_contact_.push_back(t.pressure_contact);
  z_.push_back(t.contact_number);
  kinetic_.push_back(t.temperature + spin / n);
  elastic_.push_back(s.model.elastic_energy(s.state) / n);
}

ThermoSummary ThermoObserver::second_half() const {
  // The second half of production: samples after its midpoint.
  const double middle = first_ + 0.5 * double(last_ - first_);
  std::vector<double> t, pk, pc, z, p;
  for (std::size_t k = 0; k < step_.size(); ++k) {
    if (step_[k] <= middle) continue;
    t.push_back(temperature_[k]);
    pk.push_back(p_kinetic_[k]);
    pc.push_back(p_contact_[k]);
    z.push_back(z_[k]);
    p.push_back(p_kinetic_[k] + p_contact_[k]);
  }
  ThermoSummary out;
  out.temperature = block_mean(t);
  out.pressure = block_mean(p);
  out.pressure_contact = block_mean(pc);
  out.contact_number = block_mean(z);
  out.samples = t.size();
  return out;
}

std::vector<std::pair<const char*, std::vector<double>*>> ThermoObserver::series() {
  return {{"time", &time_},
          {"temperature", &temperature_},
          {"pressure_kinetic", &p_kinetic_},
          {"pressure_contact", &p_contact_},
          {"contact_number", &z_},
          {"kinetic_energy", &kinetic_},
          {"elastic_energy", &elastic_}};
}

std::vector<std::pair<const char*, const std::vector<double>*>> ThermoObserver::series() const {
  std::vector<std::pair<const char*, const std::vector<double>*>> out;
  for (const auto& [name, v] : const_cast<ThermoObserver*>(this)->series())
    out.emplace_back(name, v);
  return out;
}

void ThermoObserver::save(Archive& out) const {
  out.put_reals("step", step_);
  for (const auto& [name, v] : series())
    out.put_reals(name, *v);
}

void ThermoObserver::load(const Archive& in) {
  step_ = in.get_reals("step");
  for (const auto& [name, v] : series())
    *v = in.get_reals(name);
}

void ThermoObserver::write(const io::Group& g) const {
  std::vector<double> pressure(step_.size()), reduced(step_.size());
  for (std::size_t k = 0; k < step_.size(); ++k) {
    pressure[k] = p_kinetic_[k] + p_contact_[k];
    reduced[k] = pressure[k] / kn_;
  }
  g.dataset("step", std::vector<long long>(step_.begin(), step_.end()));
  for (const auto& [name, v] : series())
    if (std::string(name) != "pressure_kinetic") g.dataset(name, *v);
  g.dataset("pressure", pressure);
  g.dataset("pressure_over_kn", reduced);
}

} // namespace granudiff
