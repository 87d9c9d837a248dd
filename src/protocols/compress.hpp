#pragma once
// Quasistatic compression, the seed's preparation protocol.
//
// Start (src/scene/packing_params.hpp, built by the run layer from a scene): the disks (random
// sequential placement, src/protocols/placement.hpp, unless initial.position is given) in the
// initial box (system.box, or the seed-shaped 57 : 102 box of area fraction
// prepare.phi_initial), at rest, without agitation. Then, until the target:
//   1. affine compression: phi <- min(phi + dphi, target), with dphi = prepare.dphi_coarse (0.01)
//      up to prepare.phi_fine (0.7, far below jamming for any friction: the random-loose limit of
//      frictional disks is about 0.77) and prepare.dphi (1e-3) above it; box and unwrapped
//      positions are scaled by sqrt(phi_old / phi_new) about the origin (minimum-image separations
//      scale the same way); contact histories are kept;
//   2. relaxation to mechanical equilibrium by FIRE (src/protocols/fire.hpp) until the largest
//      net force and torque / R are below prepare.force_tolerance; a relaxation that needs more
//      than prepare.max_relax_steps iterations is an InputError naming that key (exit 2).
// Deterministic for a seed (placement and FIRE draw nothing else; one thread).
//
// Measures of a relaxed packing (at rest, so the virial has no kinetic part):
//   pressure P = sum_contacts r_ij F_n,ij / (2 A), contact number z = 2 (touching pairs) / N
//   (rattlers included), elastic energy per disk E = (1/N) sum_contacts [(2/5) Kn delta^{5/2} +
//   (1/2) Kt delta^{1/2} s^2], residual max_i max(|F_i|, |tau_i| / R_i), and the largest overlap
//   delta / (R_i + R_j).
#include "models/model.hpp"
#include "src/core/state.hpp"
#include "src/io/packing_file.hpp"
#include "src/protocols/fire.hpp"
#include "src/scene/packing_params.hpp"
#include "src/scene/prepare_params.hpp"

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

namespace granudiff {

struct PackingMeasures {
  double phi = 0, pressure = 0, contact_number = 0, energy = 0, residual = 0, max_overlap = 0;
};

struct CompressionStep {
  int index = 0;                // 0: the initial placement
  PackingMeasures measures;     // after the relaxation
  std::int64_t relax_steps = 0; // FIRE iterations of this step
};

class Packing {
public:
  // Places the disks in the initial box (params.lx, params.ly); no relaxation yet. Keeps what it
  // needs of `params` (the [prepare] keys, the seed, the preparation key).
  explicit Packing(const PackingParams& params);

  double phi() const;
  // Affine compression (or expansion) to area fraction phi; no relaxation.
  void scale_to(double phi);
  // FIRE relaxation; InputError (prepare.max_relax_steps) if it does not converge.
  FireResult relax();
  PackingMeasures measure() const;

  const PrepareParams& prepare() const { return prepare_; }
  const Box& box() const { return model_->box(); }
  const State& state() const { return state_; }
  const Model& model() const { return *model_; }

  // The packing as written to a file: positions folded into the box, the touching pairs and
  // their histories, the measures.
  PackingRecord record() const;

private:
  PrepareParams prepare_;
  std::uint64_t seed_;
  std::string preparation_key_;
  double disk_area_;
  State state_;
  std::unique_ptr<Model> model_;
  double lx0_, ly0_, phi0_; // the initial box: every box is computed from it (no drift)
};

// Compresses `packing` from its current phi to phi_target (the initial state is relaxed and
// reported first, as step 0). on_step is called after every relaxation; returning false stops
// the compression early (the jamming measurement stops past jamming).
void compress(Packing& packing, double phi_target,
              const std::function<bool(const CompressionStep&)>& on_step);

// The whole preparation of `granudiff prepare`: place, compress to phi (system.phi), report every
// step to `progress` (may be empty), and renumber the disks of each species block along a
// space-filling curve (src/protocols/reorder.hpp; the run layer's in-process preparation goes
// through here too, so both give the same packing).
struct PreparedPacking {
  PackingRecord record;
  CompressionLog log;
};
PreparedPacking prepare_packing(const PackingParams& params, double phi,
                                const std::function<void(const CompressionStep&)>& progress);

} // namespace granudiff
