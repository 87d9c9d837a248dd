#pragma once
// The pair loop of the disk model, compiled once per combination of features that a scene can
// turn on (friction, normal damping, periodicity), so the loop never branches on a feature the
// scene turned off. Pair sources: a fixed single pair for two-disk scenes (no cell list), else a
// Verlet list (models/neighbour_list.hpp).
//
// Threads (OpenMP) and determinism: each thread owns a segment of every species block
// (src/core/pair_index.hpp, owned_ranges) and sums its disks' forces in list order itself,
// computing a pair whose disks have two owners on both sides; the virial is summed per block of
// kDiskBlock disks, then over the blocks in order. No sum depends on the thread count, so every
// count gives the same bits (README "Threads").
#include "models/contact_law.hpp"
#include "models/model.hpp"
#include "models/neighbour_list.hpp"
#include "src/core/threads.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <optional>

namespace granudiff {

template <class Law, bool Periodic> class DiskModel final : public Model {
public:
  DiskModel(Particles p, Box b, std::optional<Agitation> a, Law law,
            std::optional<NeighbourList> list)
      : Model(std::move(p), b, a), law_(law), list_(std::move(list)) {}

  void refresh_pairs(State& state) override {
    if (list_) {
      list_->refresh(state, particles_.radius, Law::has_history);
    } else if (state.pairs.empty()) { // two-disk scene: one fixed pair
      state.pairs = std::vector<Pair>{{0, 1}};
      if constexpr (Law::has_history) state.history.assign(1, 0.0);
    }
    // Pairs set from outside (a file, a copy) get their index here; the list builds its own.
    if (!state.pair_index.matches(state.size(), state.pairs))
      build_pair_index(state.pairs, state.position, box_, images_hold(), state.pair_index);
  }

  void set_box(const Box& box) override {
    box_ = box;
    inv_lx_ = 1 / box.lx;
    inv_ly_ = 1 / box.ly;
    if (list_) list_->set_box(box);
  }
  void save(Archive& out) const override {
    if (list_) list_->save(out);
  }
  void load(const Archive& in) override {
    if (list_) list_->load(in);
  }

  bool has_history() const override { return Law::has_history; }
  long neighbour_builds() const override { return list_ ? list_->builds() : 0; }

  void evaluate(const State& state, double h, Forces& out) const override {
    const int n = state.size();
    const std::size_t np = state.pairs.size();
    out.force.resize(2, n);
    out.torque.resize(n);
    if constexpr (Law::has_history) {
      out.history.resize(np);
      out.slip_rate.resize(np);
    }
    // The state's index when built for its pairs (O(1) to check), else one of our own.
    const PairIndex* index = &state.pair_index;
    if (!index->matches(n, state.pairs)) {
      build_pair_index(state.pairs, state.position, box_, images_hold(), out.own_index);
      index = &out.own_index;
    }
    const bool images = Periodic && index->has_images(box_);
    // Few pairs: one thread (same bits, no wake-up cost; src/core/threads.hpp).
    const int threads = state.pairs.size() < kParallelMin ? 1 : thread_count();
    owned_ranges(*index, particles_.radius, threads, out.ranges);
    out.owner.resize(n);
    out.block_sums.resize(out.ranges.sum_slots());
    if (images)
      evaluate_owned<Image::stored>(state, *index, h, out);
    else
      evaluate_owned<Image::rounded>(state, *index, h, out);

    out.virial = 0;
    out.contacts = 0;
    out.max_overlap = 0;
    for (const BlockSums& s : out.block_sums) {
      out.virial += s.virial;
      out.contacts += s.contacts;
      out.max_overlap = std::max(out.max_overlap, s.max_overlap);
      note_overlap(s);
    }
  }

  double elastic_energy(const State& state) const override {
    const bool history = Law::has_history && state.history.size() == state.pairs.size();
    double energy = 0;
    for (std::size_t k = 0; k < state.pairs.size(); ++k) {
      const Pair& p = state.pairs[k];
      const auto s = separation<Periodic>(box_, state.position, p.i, p.j);
      ContactGeometry g =
          pair_geometry(s.dx, s.dy, s.r2(), particles_.radius[p.i] + particles_.radius[p.j]);
      if (g.delta <= 0) continue;
      g.sqrt_delta = std::sqrt(g.delta);
      energy += law_.normal.energy(g);
      if (history) energy += law_.tangential.energy(g, state.history[k]);
    }
    return energy;
  }
  double normal_stiffness() const override { return law_.normal.kn; }
  ImpactScale impact(double m_eff, double v0) const override {
    return {law_.normal.impact_overlap(m_eff, v0), law_.normal.collision_time(m_eff, v0),
            law_.damping.stability_factor(m_eff, law_.normal.impact_frequency(m_eff, v0))};
  }
  double impact_speed(double m_eff, double vn, double delta) const override {
    return law_.normal.impact_speed(m_eff, vn, delta);
  }
  double stiffness_for_overlap(double overlap, double target) const override {
    return law_.normal.stiffness_for_overlap(overlap, target);
  }

  void event_functions(const State& state, std::vector<double>& out) const override {
    out.assign(2 * state.pairs.size(), 1.0);
    const auto& x = state.position;
    const auto& v = state.velocity;
    const auto& radius = particles_.radius;
    for (std::size_t k = 0; k < state.pairs.size(); ++k) {
      const Pair& p = state.pairs[k];
      const auto s = separation<Periodic>(box_, x, p.i, p.j);
      ContactGeometry g = pair_geometry(s.dx, s.dy, s.r2(), radius[p.i] + radius[p.j]);
      out[2 * k] = -g.delta;
      if constexpr (Law::can_clamp) {
        // Continued to separated pairs with delta_+ = 0 (the damping term alone), so that
        // neither onset nor release is a sign change of this function.
        g.delta = std::max(0.0, g.delta);
        g.sqrt_delta = std::sqrt(g.delta);
        set_normal_rate(g, v(0, p.i) - v(0, p.j), v(1, p.i) - v(1, p.j));
        out[2 * k + 1] = law_.unclamped_normal(g);
      }
    }
  }

private:
  // How the pair loop finds the minimum image in a periodic box: the shift stored with the pair
  // index at the list build, or by rounding dx / lx (the same value; src/core/pair_index.hpp).
  enum class Image { stored, rounded };

  // True when stored image shifts hold until the next list build (src/core/pair_index.hpp);
  // never for a fixed pair (no list, no rebuild bound on how far the disks go).
  bool images_hold() const { return Periodic && list_ && list_->images_hold(); }

  // The terms of listed pair k, or nothing when it does not touch (then its history and slip
  // rate are written 0, the erased history). Returns true when it touches. Own: the call of the
  // thread that owns i, the only one that writes the pair's history, slip rate and sums (the
  // owner of j computes the same terms again for its own disk).
  template <Image How, bool Own>
  bool pair_term(const State& state, const PairIndex& index, double h, std::size_t k, int i, int j,
                 Forces& out, PairTerms& t, BlockSums& sums) const {
    const double* x = state.position.data();
    const double* radius = particles_.radius.data();
    double dx = x[2 * i] - x[2 * j], dy = x[2 * i + 1] - x[2 * j + 1];
    if constexpr (Periodic && How == Image::stored) {
      dx -= index.shift_x(k);
      dy -= index.shift_y(k);
    } else if constexpr (Periodic) {
      dx -= box_.lx * round_to_integer(dx * inv_lx_);
      dy -= box_.ly * round_to_integer(dy * inv_ly_);
    }
    const double reach = radius[i] + radius[j];
    const double r2 = dx * dx + dy * dy;
    if (r2 >= reach * reach) {
      if constexpr (Law::has_history && Own) out.history[k] = 0, out.slip_rate[k] = 0;
      return false;
    }
    const double* v = state.velocity.data();
    const double* w = state.omega.data();
    ContactGeometry g = pair_geometry(dx, dy, r2, reach);
    g.sqrt_delta = std::sqrt(g.delta);
    const double dvx = v[2 * i] - v[2 * j], dvy = v[2 * i + 1] - v[2 * j + 1];
    set_normal_rate(g, dvx, dvy);
    double s_trial = 0;
    if constexpr (Law::has_history) {
      set_slip(g, radius[i], radius[j], dvx, dvy, w[i], w[j]);
      s_trial = state.history[k] + h * g.vt;
    }
    const PairForce f = law_.evaluate(g, s_trial);
    // F on i = fn n + ft t with t = (-n_y, n_x); the opposite on j.
    t.fx = f.fn * g.nx - f.ft * g.ny;
    t.fy = f.fn * g.ny + f.ft * g.nx;
    if constexpr (Law::has_history) {
      if constexpr (Own) {
        out.history[k] = f.history;
        out.slip_rate[k] = g.vt;
      }
      // Torque of F_t t applied at the contact point: arm -l_i n on i, +l_j n on j; both
      // give tau = -l F_t (same sign on the two disks).
      t.torque_i = -g.li * f.ft;
      t.torque_j = -g.lj * f.ft;
    }
    if constexpr (Own) {
      sums.virial += g.r * f.fn;
      ++sums.contacts;
      if (const double overlap = g.delta / reach; overlap > sums.max_overlap) { // deepest so far
        sums.max_overlap = overlap;
        sums.max_i = i;
        sums.max_j = j;
      }
    }
    return true;
  }

  // Each thread t owns the segments [r.start(b, t), r.start(b, t + 1)) of the species blocks b
  // (owned_ranges) and sums its disks' forces itself, with no scratch, going up the index range:
  // for each block, the pairs (i, d) of its disks d whose i lies in the other threads' disks
  // since its last segment (recomputed here, without history or sums: the owner of i computes
  // them too), then its own segment's pairs in list order, adding to j as well when it owns j.
  // Disk d thus receives its terms in increasing pair order, as on one thread (every pair with
  // j == d precedes those with i == d, src/core/pair_index.hpp), so the bits do not depend on
  // the thread count. The virial and overlap sums run over each disk block's own pairs.
  template <Image How>
  void evaluate_owned(const State& state, const PairIndex& index, double h, Forces& out) const {
    const OwnedRanges& r = out.ranges;
    const int threads = r.threads, blocks = static_cast<int>(r.block_start.size()) - 1;
    const Pair* pairs = state.pairs.data();
    const std::int32_t* row = index.row_start.data();
    const std::int32_t* col = index.column_start.data();
    const std::int32_t* col_pair = index.column_pair.data();
    double* force = out.force.data();
    double* torque = out.torque.data();
    int* owner = out.owner.data();
#pragma omp parallel num_threads(threads) if (threads > 1)
    {
      const int t = threads > 1 ? omp_get_thread_num() : 0;
      for (int b = 0; b < blocks; ++b)
        for (int d = r.start(b, t); d < r.start(b, t + 1); ++d) {
          force[2 * d] = force[2 * d + 1] = torque[d] = 0;
          owner[d] = t;
        }
      if (threads > 1) {
#pragma omp barrier
      }
      // The pairs (i, d) of every own disk d with i in [a, b), another thread's disks.
      const auto incoming = [&](int a, int b) {
        BlockSums unused;
        for (int s = 0; s < blocks; ++s)
          for (int d = std::max(a, r.start(s, t)); d < r.start(s, t + 1); ++d)
            for (int c = col[d]; c < col[d + 1]; ++c) {
              const std::size_t k = col_pair[c];
              const int i = pairs[k].i;
              if (i < a) continue;
              if (i >= b) break; // column entries increase in pair order, hence in i
              PairTerms term;
              if (!pair_term<How, false>(state, index, h, k, i, d, out, term, unused)) continue;
              force[2 * d] -= term.fx;
              force[2 * d + 1] -= term.fy;
              if constexpr (Law::has_history) torque[d] += term.torque_j;
            }
      };
      int foreign = 0; // start of the disks since the last own segment
      for (int s = 0; s < blocks; ++s) {
        const int d0 = r.start(s, t), d1 = r.start(s, t + 1);
        if (foreign < d0) incoming(foreign, d0);
        for (int q0 = d0; q0 < d1; q0 += kDiskBlock) {
          BlockSums sums;
          const int q1 = std::min(d1, q0 + kDiskBlock);
          for (std::size_t k = row[q0]; k < std::size_t(row[q1]); ++k) {
            const int i = pairs[k].i, j = pairs[k].j;
            PairTerms term;
            if (!pair_term<How, true>(state, index, h, k, i, j, out, term, sums)) continue;
            force[2 * i] += term.fx;
            force[2 * i + 1] += term.fy;
            if constexpr (Law::has_history) torque[i] += term.torque_i;
            if (owner[j] == t) {
              force[2 * j] -= term.fx;
              force[2 * j + 1] -= term.fy;
              if constexpr (Law::has_history) torque[j] += term.torque_j;
            }
          }
          out.block_sums[r.sum_slot(s, q0)] = sums;
        }
        foreign = d1;
      }
    }
  }

  Law law_;
  std::optional<NeighbourList> list_;
  double inv_lx_ = 1 / box_.lx, inv_ly_ = 1 / box_.ly;
};

} // namespace granudiff
