#pragma once
// The model as steppers see it: the deterministic right-hand side (contact forces and torques,
// with the tangential history as state) plus the agitation parameters.
//
// Contract:
//  - refresh_pairs(state) is called by a stepper after it moves positions and before it calls
//    evaluate(); it rebuilds the pair list when a disk moved more than half the skin since the
//    last build, carrying every history over. It changes nothing else.
//    A stepper that moves every disk in a pass of its own may count there the disks beyond the
//    list's skin check (skin_check before the move, then refresh_pairs_counted after it): the
//    same decision and the same list, one pass over the disks fewer. refresh_pairs_counted with
//    a count of 0 and a non-null skin_check().reference leaves the pairs and histories as they
//    are (a stepper may then keep per-pair arrays of the step across the refresh).
//  - evaluate(state, h, out) is pure (const, touches only `out`): forces and torques at the
//    state's positions and velocities, with each pair's history advanced to
//    s_trial = s + h v_t and projected on the Coulomb cap. out.history holds the projected
//    trial histories (0 for pairs not touching); the stepper commits the history to the state
//    once per accepted step (commit_history). h = 0 evaluates with the stored history, which is
//    then projected, and fills out.slip_rate with the slip velocities v_t = ds/dt (0 for pairs
//    not touching) for a stepper that integrates s itself (heun, euler, ARKODE); with h > 0 the
//    evaluation advances s itself and out.slip_rate is left empty (the verlet family needs no
//    rates, and at N = 1e6 they would be 22 bytes per disk written every step). An evaluation
//    at h = 0 into an `out` with want_history = false leaves out.history empty (a stage whose
//    projected histories are never read). An evaluation at h = 0 may also be given
//    out.history_step: it then starts from the stored histories advanced by that step,
//    s + scale (rate_a + rate_b) per listed pair, in place of s (heun's stages, without a pass
//    that writes them).
#include "models/agitation.hpp"
#include "models/neighbour_list.hpp"
#include "src/core/archive.hpp"
#include "src/core/box.hpp"
#include "src/core/particles.hpp"
#include "src/core/state.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <optional>
#include <vector>

namespace granudiff {

// A head-on impact of the contact law at relative normal speed v0 (README "Stability"): its
// deepest overlap, its duration, and the factor (<= 1) by which the law's damping lowers a
// stepper's undamped stability limit.
struct ImpactScale {
  double max_overlap, collision_time, damping_factor;
};

// Partial sums over one fixed block of pairs (the virial's sum order is the blocks').
struct BlockSums {
  double virial = 0;
  int contacts = 0;
  double max_overlap = 0;
  int max_i = -1, max_j = -1; // the pair of max_overlap
};

// The largest delta / (R_i + R_j) met, and its pair (-1, -1: none touching).
struct PeakOverlap {
  double value = 0;
  int i = -1, j = -1;
};

// An increment of the stored histories, for Forces::history_step (none: rate_a null).
struct HistoryStep {
  const double* rate_a = nullptr;
  const double* rate_b = nullptr;
  double scale = 0;
};

struct Forces {
  Eigen::Array2Xd force;         // on each disk
  Eigen::ArrayXd torque;         // about +z
  std::vector<double> history;   // projected trial history per listed pair (empty: frictionless)
  std::vector<double> slip_rate; // v_t per listed pair (empty: frictionless, or h > 0)
  // Set by the caller: false when an evaluation at h = 0 is a stage whose projected histories
  // are never read (the caller integrates s from the slip rates); `history` is then left empty.
  bool want_history = true;
  // Set by the caller, at h = 0 only (models/model.hpp, contract): the stored histories the
  // evaluation starts from are s + scale * rate_a (rate_b null) or s + scale * (rate_a + rate_b),
  // per listed pair of the state (arrays of its pairs' size, not this Forces' own outputs).
  HistoryStep history_step;
  double virial = 0;      // sum over contacts of r_ij . F_ij (for the pressure)
  int contacts = 0;       // touching pairs
  double max_overlap = 0; // largest delta / (R_i + R_j)
  // Scratch of the evaluation (not results): the threads' disk ranges (with the pairs each
  // computes again), the sums per disk block, and a pair index for a state whose own does not
  // match its pairs.
  OwnedRanges ranges;
  std::vector<BlockSums> block_sums;
  PairIndex own_index;
};

class Model {
public:
  virtual ~Model() = default;
  virtual void refresh_pairs(State& state) = 0;
  // The list's check (models/neighbour_list.hpp; none without a list), taken before the move.
  virtual SkinCheck skin_check(const State& /*state*/) const { return {}; }
  // refresh_pairs, given the count of disks beyond skin_check() at the moved positions (0 when
  // its reference was null: the list is then built).
  virtual void refresh_pairs_counted(State& state, long /*beyond*/) { refresh_pairs(state); }
  virtual void evaluate(const State& state, double h, Forces& out) const = 0;
  virtual bool has_history() const = 0;
  virtual long neighbour_builds() const = 0;
  // The elastic energy of the contacts at the state's positions and stored histories, the
  // potential of the contact law (README "Model"); pure, one pass over the pair list.
  virtual double elastic_energy(const State& state) const = 0;
  // The normal law's stiffness Kn: the unit of the reduced pressure P / Kn.
  virtual double normal_stiffness() const = 0;
  // The law's time scale, for the stability check: the impact at relative normal speed v0 > 0
  // of reduced mass m_eff; the speed of the impact with the energy of normal speed vn at
  // overlap delta; and the stiffness at which an impact reaching `overlap` would reach `target`.
  virtual ImpactScale impact(double m_eff, double v0) const = 0;
  virtual double impact_speed(double m_eff, double vn, double delta) const = 0;
  virtual double stiffness_for_overlap(double overlap, double target) const = 0;

  // Stability diagnostic, never read by the dynamics: the largest delta / (R_i + R_j) met by any
  // evaluation since the last call, and its pair, so a blow-up between two checks is not missed.
  PeakOverlap take_peak_overlap() const {
    const PeakOverlap p = peak_overlap_;
    peak_overlap_ = {};
    return p;
  }

  // Event functions for steppers that restart at the non-smooth points of the force law (the
  // ARKODE stepper locates their roots in two-disk scenes). For listed pair k:
  //   out[2k]     surface gap r - R_i - R_j: a sign change is contact onset (-) or release (+);
  //   out[2k + 1] the total normal force before the clamp at 0, F_el(delta_+) + F_damp, whose
  //               sign change marks where max(0, .) switches; +1 for a law that cannot clamp.
  // Both are continuous in (x, v). Pure; the default reports no events.
  virtual void event_functions(const State& /*state*/, std::vector<double>& out) const {
    out.clear();
  }

  // Run parameters a protocol changes on the live model, without rebuilding it or the stepper:
  // the kick strength (temperature calibration) and the box (compression; the pair list is
  // rebuilt at the next refresh_pairs, histories carried over).
  void set_kick_strength(double Gamma) { agitation_.value().Gamma = Gamma; }
  virtual void set_box(const Box& box) = 0;
  // What the model carries between steps besides the State (the neighbour list's reference
  // positions and build count), for checkpoints: load() on a model built from the same scene
  // restores it.
  virtual void save(Archive& out) const = 0;
  virtual void load(const Archive& in) = 0;
  // Frees the buffers the model keeps between neighbour-list builds (the next build maps them
  // anew), before a checkpoint or the run file's end, whose copies would add to them (README
  // "Memory"). Changes no result.
  virtual void release_buffers() {}

  const Particles& particles() const { return particles_; }
  const Box& box() const { return box_; }
  const std::optional<Agitation>& agitation() const { return agitation_; }

protected:
  Model(Particles p, Box b, std::optional<Agitation> a)
      : particles_(std::move(p)), box_(b), agitation_(a) {}
  void note_overlap(const BlockSums& s) const {
    if (s.max_overlap > peak_overlap_.value) peak_overlap_ = {s.max_overlap, s.max_i, s.max_j};
  }

  Particles particles_;
  Box box_;
  std::optional<Agitation> agitation_;

private:
  mutable PeakOverlap peak_overlap_;
};

// Makes the evaluated trial histories the state's (a swap: f.history is left stale).
inline void commit_history(State& state, Forces& f) {
  state.history.swap(f.history);
}

} // namespace granudiff
