#include "src/scene/prepare_params.hpp"

#include "src/scene/model_params.hpp"
#include "src/scene/reader.hpp"

#include <cmath>

namespace granudiff {

namespace {

const std::string kWhenPrepare = "prepare, jam, and a run at system.phi without initial.from";

const Key kPhiInitial{"prepare.phi_initial", 0.4,
                      "area fraction of the default placement box, in (0, 0.55]", kWhenPrepare};
const Key kDphi{"prepare.dphi", 1e-3, "compression step in phi above phi_fine, in (0, 0.05]",
                kWhenPrepare};
const Key kDphiCoarse{"prepare.dphi_coarse", 0.01,
                      "compression step below phi_fine, >= dphi and <= 0.05", kWhenPrepare};
const Key kPhiFine{"prepare.phi_fine", 0.7,
                   "where the fine steps start (far below jamming for any mu), in (0, 0.9069)",
                   kWhenPrepare};
const Key kForceTolerance{"prepare.force_tolerance", 1e-4,
                          "relaxed when max |F_i| and max |tau_i| / R_i are below, > 0",
                          kWhenPrepare};
const Key kFireDt{"prepare.fire_dt", 3e-4,
                  "FIRE's initial step (its largest is 10 times this), > 0", kWhenPrepare};
const Key kMaxRelaxSteps{"prepare.max_relax_steps", 200'000,
                         "FIRE iterations per relaxation, >= 1; more is a compression that "
                         "failed (exit 2)",
                         kWhenPrepare};

const std::string kWhenJam = "jam";
const Key kSeeds{"jam.seeds", 5, "packings measured, seeds run.seed + 0, 1, ...; 1 to 10000",
                 kWhenJam};
const Key kPressureThreshold{"jam.pressure_threshold", 1e-6,
                             "phi_J: the jammed branch has P / Kn above this, > 0", kWhenJam};
const Key kPressureStop{"jam.pressure_stop", 1e-4,
                        "stop compressing once P / Kn exceeds this, > pressure_threshold",
                        kWhenJam};
const Key kPhiMax{"jam.phi_max", 0.9,
                  "... or at this phi (no jamming below it is an error), in (0, 0.9069)", kWhenJam};

} // namespace

PrepareParams read_prepare(Reader& in) {
  PrepareParams p;
  p.phi_initial = in.number(kPhiInitial);
  in.require(
      p.phi_initial > 0 && p.phi_initial <= 0.55, kPhiInitial, p.phi_initial,
      "must be > 0 and at most 0.55 (random sequential placement of disks stalls near 0.55)");
  p.dphi = in.number(kDphi);
  in.require(p.dphi > 0 && p.dphi <= 0.05, kDphi, p.dphi, "must be > 0 and at most 0.05");
  p.dphi_coarse = in.number(kDphiCoarse);
  in.require(p.dphi_coarse >= p.dphi && p.dphi_coarse <= 0.05, kDphiCoarse, p.dphi_coarse,
             "must be at least prepare.dphi = " + show_number(p.dphi) + " and at most 0.05");
  p.phi_fine = in.number(kPhiFine);
  in.require(p.phi_fine > 0 && p.phi_fine < kClosePacking, kPhiFine, p.phi_fine,
             "must be > 0 and below 0.9069");
  p.force_tolerance = in.number(kForceTolerance);
  in.require(p.force_tolerance > 0 && std::isfinite(p.force_tolerance), kForceTolerance,
             p.force_tolerance, "must be > 0");
  p.fire_dt = in.number(kFireDt);
  in.require(p.fire_dt > 0 && std::isfinite(p.fire_dt), kFireDt, p.fire_dt, "must be > 0");
  p.max_relax_steps = in.integer(kMaxRelaxSteps);
  in.require(p.max_relax_steps >= 1, kMaxRelaxSteps, double(p.max_relax_steps), "must be >= 1");
  return p;
}

JamParams read_jam(Reader& in) {
  JamParams j;
  j.seeds = in.integer(kSeeds);
  in.require(j.seeds >= 1 && j.seeds <= 10000, kSeeds, double(j.seeds),
             "must be an integer from 1 to 10000");
  j.pressure_threshold = in.number(kPressureThreshold);
  in.require(j.pressure_threshold > 0 && std::isfinite(j.pressure_threshold), kPressureThreshold,
             j.pressure_threshold, "must be > 0 (pressure in units of Kn)");
  j.pressure_stop = in.number(kPressureStop);
  in.require(j.pressure_stop > j.pressure_threshold && std::isfinite(j.pressure_stop),
             kPressureStop, j.pressure_stop,
             "must exceed jam.pressure_threshold = " + show_number(j.pressure_threshold));
  j.phi_max = in.number(kPhiMax);
  in.require(j.phi_max > 0 && j.phi_max < kClosePacking, kPhiMax, j.phi_max,
             "must be > 0 and below the close-packing fraction 0.9069 of disks");
  return j;
}

} // namespace granudiff
