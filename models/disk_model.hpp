#pragma once
// The pair loop of the disk model, compiled once per combination of features that a scene can
// turn on (friction, normal damping, periodicity), so the loop never branches on a feature the
// scene turned off. Pair sources: a fixed single pair for two-disk scenes (no cell list), else a
// Verlet list (models/neighbour_list.hpp).
//
// Threads (OpenMP) and determinism: the pair terms are computed in parallel into per-pair
// arrays, then each disk sums its own pairs in list order (src/core/pair_index.hpp); the virial
// is summed in fixed blocks of pairs, then over the blocks in order. No sum depends on the
// thread count, so every count gives the same bits.
#include "models/contact_law.hpp"
#include "models/model.hpp"
#include "models/neighbour_list.hpp"
#include "src/core/threads.hpp"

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
    const std::size_t blocks = (np + kBlock - 1) / kBlock;
    out.block_sums.resize(blocks);
    // The state's index when built for its pairs (O(1) to check), else one of our own.
    const PairIndex* index = &state.pair_index;
    if (!index->matches(n, state.pairs)) {
      build_pair_index(state.pairs, state.position, box_, images_hold(), out.own_index);
      index = &out.own_index;
    }
    const bool images = Periodic && index->has_images(box_);
    // Few pairs: one thread (same bits, no wake-up cost; src/core/threads.hpp).
    const bool serial = thread_count() == 1 || state.pairs.size() < kParallelMin;
    if (serial && images)
      evaluate_serial<Image::stored>(state, *index, h, out);
    else if (serial)
      evaluate_serial<Image::rounded>(state, *index, h, out);
    else if (images)
      evaluate_threaded<Image::stored>(state, *index, h, out);
    else
      evaluate_threaded<Image::rounded>(state, *index, h, out);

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
  // rate are written 0, the erased history). Returns true when it touches.
  template <Image How>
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
      if constexpr (Law::has_history) out.history[k] = 0, out.slip_rate[k] = 0;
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
      out.history[k] = f.history;
      out.slip_rate[k] = g.vt;
      // Torque of F_t t applied at the contact point: arm -l_i n on i, +l_j n on j; both
      // give tau = -l F_t (same sign on the two disks).
      t.torque_i = -g.li * f.ft;
      t.torque_j = -g.lj * f.ft;
    }
    sums.virial += g.r * f.fn;
    ++sums.contacts;
    if (const double overlap = g.delta / reach; overlap > sums.max_overlap) { // deepest so far
      sums.max_overlap = overlap;
      sums.max_i = i;
      sums.max_j = j;
    }
    return true;
  }

  // One thread: each pair's terms go straight into the per-disk sums, in pair order. Disk d
  // then receives its terms in increasing pair order starting from 0, which is the order of the
  // threaded path's per-disk sum (j entries before i entries, src/core/pair_index.hpp), so the
  // bits are the same; no per-pair scratch and no summing pass.
  template <Image How>
  void evaluate_serial(const State& state, const PairIndex& index, double h, Forces& out) const {
    out.force.setZero();
    out.torque.setZero();
    double* force = out.force.data();
    double* torque = out.torque.data();
    const Pair* pairs = state.pairs.data();
    const std::size_t np = state.pairs.size();
    for (std::size_t b = 0; b < out.block_sums.size(); ++b) {
      BlockSums sums;
      const std::size_t end = std::min(np, (b + 1) * kBlock);
      for (std::size_t k = b * kBlock; k < end; ++k) {
        const int i = pairs[k].i, j = pairs[k].j;
        PairTerms t;
        if (!pair_term<How>(state, index, h, k, i, j, out, t, sums)) continue;
        force[2 * i] += t.fx;
        force[2 * i + 1] += t.fy;
        force[2 * j] -= t.fx;
        force[2 * j + 1] -= t.fy;
        if constexpr (Law::has_history) {
          torque[i] += t.torque_i;
          torque[j] += t.torque_j;
        }
      }
      out.block_sums[b] = sums;
    }
  }

  // Several threads: the pair terms in parallel into per-pair scratch, then each disk sums its
  // own pairs in list order through the per-disk index.
  template <Image How>
  void evaluate_threaded(const State& state, const PairIndex& index, double h, Forces& out) const {
    const int n = state.size();
    const std::size_t np = state.pairs.size();
    const std::size_t blocks = out.block_sums.size();
    out.pair_terms.resize(np);
    const Pair* pairs = state.pairs.data();
    PairTerms* terms = out.pair_terms.data();

#pragma omp parallel
    {
#pragma omp for schedule(static)
      for (std::size_t b = 0; b < blocks; ++b) {
        BlockSums sums;
        const std::size_t end = std::min(np, (b + 1) * kBlock);
        for (std::size_t k = b * kBlock; k < end; ++k) {
          const int i = pairs[k].i, j = pairs[k].j;
          if (!pair_term<How>(state, index, h, k, i, j, out, terms[k], sums))
            terms[k] = PairTerms{};
        }
        out.block_sums[b] = sums;
      }

      // Each disk sums its pairs in list order: as j (minus), then as i (plus).
      const std::int32_t* row = index.row_start.data();
      const std::int32_t* col = index.column_start.data();
      const std::int32_t* col_pair = index.column_pair.data();
      double* force = out.force.data();
      double* torque = out.torque.data();
#pragma omp for schedule(static)
      for (int d = 0; d < n; ++d) {
        double fx = 0, fy = 0, tz = 0;
        for (int c = col[d]; c < col[d + 1]; ++c) {
          const PairTerms& t = terms[col_pair[c]];
          fx -= t.fx;
          fy -= t.fy;
          if constexpr (Law::has_history) tz += t.torque_j;
        }
        for (int k = row[d]; k < row[d + 1]; ++k) {
          const PairTerms& t = terms[k];
          fx += t.fx;
          fy += t.fy;
          if constexpr (Law::has_history) tz += t.torque_i;
        }
        force[2 * d] = fx;
        force[2 * d + 1] = fy;
        torque[d] = tz;
      }
    }
  }

  // Pairs per block of the virial sum: fixed, so the sum's order is the same on any thread count.
  static constexpr std::size_t kBlock = 512;
  Law law_;
  std::optional<NeighbourList> list_;
  double inv_lx_ = 1 / box_.lx, inv_ly_ = 1 / box_.ly;
};

} // namespace granudiff
