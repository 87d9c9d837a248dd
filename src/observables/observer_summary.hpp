#pragma once
// What observers contribute to a run's summary (RunResult and the run file's /summary): each
// observer fills its own part in Observer::summary; a part stays empty without its observer.
#include "src/core/block_stats.hpp"
#include "src/observables/diffusion_fit.hpp"

#include <cstddef>
#include <optional>

namespace granudiff {

// /thermo over the second half of production (src/observables/thermo.hpp).
struct ThermoSummary {
  MeanError temperature, pressure, pressure_contact, contact_number;
  std::size_t samples = 0; // 0: no thermo observer (every mean NaN)
};

struct ObserverSummary {
  std::optional<ThermoSummary> thermo;   // from /thermo
  std::optional<DiffusionFit> diffusion; // from /displacement: its D fit
};

} // namespace granudiff
