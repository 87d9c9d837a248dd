#pragma once
// Instantaneous thermodynamic readings of a state (read-only observers).
//   T = m <v^2> / 2 per disk, translational velocities only (the seed's definition; in 2D this is
//       the kinetic energy per disk);
//   P = (sum_i m_i v_i^2 + sum_contacts r_ij . F_ij) / (2 A), the 2D virial pressure, reported as
//       its kinetic and contact parts;
//   z = 2 (touching pairs) / N, the mean contact number.
#include "models/model.hpp"
#include "src/core/state.hpp"

namespace granudiff {

struct ThermoSample {
  double temperature;
  double pressure_kinetic;
  double pressure_contact;
  double contact_number;
};

ThermoSample measure_thermo(const State& state, const Model& model, const Forces& forces);

} // namespace granudiff
