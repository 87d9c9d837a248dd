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
#include "src/core/pair_index.hpp"
#include "src/core/prefault.hpp"
#include "src/core/stream_store.hpp"
#include "src/core/threads.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

namespace granudiff {

// Software prefetch, in the pair loop, of the disks a chunk kPrefetchAhead pairs on will gather
// and scatter: the j of each pair (i follows the pair order, which the hardware prefetcher
// tracks). Only for states of kPrefetchMinDisks and more, larger than a last-level cache (below
// it the loads hit and the prefetches cost 4 to 7%); studies/bench/PROFILE.md, round nine.
// (Written out in the loop: as a function, GCC finds it pure and drops the call.)
constexpr std::size_t kPrefetchAhead = 512;
// The pair index's threshold too: no image shifts are stored from there on.
constexpr int kPrefetchMinDisks = kStoredImagesMaxDisks;
// And, kStreamAhead pairs on, the lines of the arrays indexed by pair (the pairs, the histories
// and rates read and written): the hardware prefetcher does not keep up with them at large N
// (PROFILE.md, round seventeen).
constexpr std::size_t kStreamAhead = 1024;

template <class Law, bool Periodic> class DiskModel final : public Model {
public:
  DiskModel(Particles p, Box b, std::optional<Agitation> a, Law law,
            std::optional<NeighbourList> list)
      : Model(std::move(p), b, a), law_(law), list_(std::move(list)) {
    // The pair loop takes each disk's radius from its species block (chunk_terms).
    if (!runs_are_species_blocks(radius_runs(particles_.radius)))
      throw std::invalid_argument("the disk model needs its radii in at most " +
                                  std::to_string(kMaxSpeciesBlocks) +
                                  " runs of equal radius (species blocks)");
  }

  void refresh_pairs(State& state) override {
    if (list_) {
      // The evaluation's owners of the disks for the list's check (O(1) once per list build).
      const bool indexed = state.pair_index.matches(state.size(), state.pairs);
      if (indexed)
        owned_ranges(state.pair_index, particles_.radius, evaluation_threads(state), check_owners_);
      list_->refresh(state, particles_.radius, Law::has_history,
                     indexed ? check_owners_ : OwnedRanges{});
    } else if (state.pairs.empty()) { // two-disk scene: one fixed pair
      state.pairs = std::vector<Pair>{{0, 1}};
      if constexpr (Law::has_history) state.history.assign(1, 0.0);
    }
    index_pairs_set_from_outside(state);
  }
  SkinCheck skin_check(const State& state) const override {
    return list_ ? list_->check(state.size()) : SkinCheck{};
  }
  void refresh_pairs_counted(State& state, long beyond) override {
    if (!list_) return refresh_pairs(state);
    list_->refresh_counted(state, particles_.radius, Law::has_history, beyond);
    index_pairs_set_from_outside(state);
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
  void release_buffers() override {
    if (list_) list_->release_buffers();
  }

  bool has_history() const override { return Law::has_history; }
  long neighbour_builds() const override { return list_ ? list_->builds() : 0; }

  void evaluate(const State& state, double h, Forces& out) const override {
    const int n = state.size();
    const std::size_t np = state.pairs.size();
    out.force.resize(2, n);
    out.torque.resize(n);
    // Slip rates only for a stepper that integrates s itself from them (h = 0, models/model.hpp).
    const bool rates = Law::has_history && h == 0;
    // Projected histories unless a stage evaluation asked for rates alone (models/model.hpp).
    const bool history = Law::has_history && (out.want_history || !rates);
    // Every pair's history and slip rate is written (chunk_terms), so nothing is kept on growth.
    resize_for_overwrite(out.history, history ? np : 0);
    resize_for_overwrite(out.slip_rate, rates ? np : 0);
    // The state's index when built for its pairs (O(1) to check), else one of our own.
    const PairIndex* index = &state.pair_index;
    if (!index->matches(n, state.pairs)) {
      build_pair_index(state.pairs, state.position, box_, images_hold(), out.own_index);
      index = &out.own_index;
    }
    const bool images = Periodic && index->has_images(box_);
    const int threads = evaluation_threads(state);
    owned_ranges(*index, particles_.radius, threads, out.ranges);
    out.block_sums.resize(out.ranges.sum_slots());
    if (images)
      evaluate_outputs<Image::stored>(state, *index, h, rates, history, out);
    else
      evaluate_outputs<Image::rounded>(state, *index, h, rates, history, out);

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

  // Few pairs: one thread (same bits, no wake-up cost; src/core/threads.hpp).
  static int evaluation_threads(const State& state) {
    return state.pairs.size() < kParallelMin ? 1 : thread_count();
  }

  // True when stored image shifts hold until the next list build (src/core/pair_index.hpp);
  // never for a fixed pair (no list, no rebuild bound on how far the disks go).
  bool images_hold() const { return Periodic && list_ && list_->images_hold(); }

  // The staged pair loop (README "Performance"): the listed pairs go through it in chunks of at
  // most kPairChunk, each in three loops.
  //  1. contact test, vectorised over all pairs of the chunk (`omp simd`: the disks' coordinates
  //     are gathered, their radii computed from the species blocks): the separation with its
  //     minimum image and the stored history (advanced by Forces::history_step when given) into
  //     the chunk's arrays, the mask `near` = touching; the owner's
  //     history and slip rate of every pair written 0 (the erased history of a separated pair;
  //     step 3 overwrites the touching ones). Then the touching pairs' chunk positions compacted
  //     into `touch` (branch-free).
  //  2. the terms of the touching pairs only, vectorised over `touch` (gathers from the chunk and
  //     from the disks' velocities and spins): geometry, law, forces, torques, history.
  //  3. serial, in pair order: the histories stored, the terms summed into the disks' forces and
  //     the block sums, so every sum keeps the order (and the bits) of a pair-by-pair loop.
  // Each pair's terms are the expressions of one scalar pair evaluation (pair_geometry, the
  // law's evaluate), lane by lane, so they do not depend on the chunking or the thread count.
  // The terms' loop runs over whole vectors of kLanes pairs (8 doubles: AVX-512; a multiple of
  // the SSE2 and AVX2 widths), the last one padded with copies of the last touching pair whose
  // results are not used, so that no scalar remainder loop runs. (The contact test is not
  // padded: a clamped pair index there keeps GCC 12 from vectorising it; its chunks are mostly
  // whole, kPairChunk pairs.)
  static constexpr int kPairChunk = 128, kLanes = 8;
  static_assert(kPairChunk % kLanes == 0);
  static int padded(int n) { return (n + kLanes - 1) / kLanes * kLanes; }
  struct alignas(64) Chunk {
    alignas(64) double dx[kPairChunk], dy[kPairChunk], r2[kPairChunk];
    alignas(64) double s_old[kPairChunk];
    alignas(64) std::int32_t i[kPairChunk], j[kPairChunk], near[kPairChunk], touch[kPairChunk];
    // Per touching pair (index into `touch`): its disks, then its terms.
    alignas(64) std::int32_t touch_i[kPairChunk], touch_j[kPairChunk];
    alignas(64) double fx[kPairChunk], fy[kPairChunk], torque_i[kPairChunk], torque_j[kPairChunk];
    alignas(64) double history[kPairChunk], slip_rate[kPairChunk], virial[kPairChunk];
    alignas(64) double overlap[kPairChunk];
  };

  // Steps 1 and 2 for the `count` <= kPairChunk pairs pair_of(0), ..., pair_of(count - 1);
  // returns the number of touching ones, c.touch[0 .. n). Own: the call of the thread that owns
  // the pairs' i, the only one that writes their histories and slip rates (zeros here, the
  // touching ones' in step 3).
  // Increment: the stored histories' increment added in the contact test (Forces::history_step): 0
  // none, 1 scale * rate_a, 2 scale * (rate_a + rate_b).
  // The disks' radii come from their species blocks (OwnedRanges::block_radii; the constructor
  // checks that the radii form such blocks), computed from the disk's index, not gathered.
  template <Image How, bool Own, bool Rates, bool History, int Increment, class PairOf>
  [[gnu::noinline]] int chunk_terms(const State& state, const PairIndex& index, double h,
                                    PairOf pair_of, int count, Forces& out, Chunk& c) const {
    const double* __restrict x = state.position.data();
    const BlockRadii blocks = out.ranges.block_radii; // a local: its values stay in registers
    const Pair* __restrict pairs = state.pairs.data();
    const double* __restrict s_in = Law::has_history ? state.history.data() : nullptr;
    const double* __restrict rate_a = out.history_step.rate_a;
    const double* __restrict rate_b = out.history_step.rate_b;
    const double step = out.history_step.scale;
    double* __restrict s_out = History ? out.history.data() : nullptr;
    double* __restrict vt_out = Rates ? out.slip_rate.data() : nullptr;
    const double lx = box_.lx, ly = box_.ly, inv_lx = inv_lx_, inv_ly = inv_ly_;
#pragma omp simd
    for (int m = 0; m < count; ++m) {
      const std::size_t k = pair_of(m);
      const int i = pairs[k].i, j = pairs[k].j;
      double dx = x[2 * i] - x[2 * j], dy = x[2 * i + 1] - x[2 * j + 1];
      if constexpr (Periodic && How == Image::stored) {
        dx -= index.shift_x(k);
        dy -= index.shift_y(k);
      } else if constexpr (Periodic) {
        dx = nearest_image(dx, lx, inv_lx);
        dy = nearest_image(dy, ly, inv_ly);
      }
      const double reach = blocks.of(i) + blocks.of(j);
      const double r2 = dx * dx + dy * dy;
      c.dx[m] = dx, c.dy[m] = dy, c.r2[m] = r2;
      c.i[m] = i, c.j[m] = j;
      c.near[m] = r2 < reach * reach;
      if constexpr (Law::has_history) {
        if constexpr (Increment == 0) c.s_old[m] = s_in[k];
        if constexpr (Increment == 1) c.s_old[m] = s_in[k] + step * rate_a[k];
        if constexpr (Increment == 2) c.s_old[m] = s_in[k] + step * (rate_a[k] + rate_b[k]);
        if constexpr (Own && History) s_out[k] = 0;
        if constexpr (Own && Rates) vt_out[k] = 0;
      }
    }
    int n = 0;
    for (int m = 0; m < count; ++m) {
      c.touch[n] = m;
      n += c.near[m];
    }
    const int n_padded = padded(n);
    for (int q = n; q < n_padded; ++q) // padding: the last touching pair again
      c.touch[q] = c.touch[n - 1];
    const double* __restrict v = state.velocity.data();
    const double* __restrict w = state.omega.data();
    // The chunk's arrays through restrict pointers. GCC 12 gathers from a pointer but not from
    // an array of a local object ("no vectype" for c.dx[m]), hence also the noinline: inlined
    // into the caller, whose local `c` is, these pointers would fold back to that object.
    const std::int32_t* __restrict touch = c.touch, * __restrict ci = c.i, * __restrict cj = c.j;
    const double* __restrict cdx = c.dx, * __restrict cdy = c.dy, * __restrict cr2 = c.r2;
    const double* __restrict cs = c.s_old;
    double* __restrict fx = c.fx, * __restrict fy = c.fy, * __restrict ti = c.torque_i;
    double* __restrict tj = c.torque_j, * __restrict hist = c.history, * __restrict vt = c.slip_rate;
    double* __restrict vir = c.virial, * __restrict ov = c.overlap;
    std::int32_t* __restrict touch_i = c.touch_i, * __restrict touch_j = c.touch_j;
    // ivdep, not `omp simd`: omp simd gives the ContactGeometry (whose address the inlined
    // helpers take) one copy per lane in memory, and GCC 12 then leaves the loop scalar for the
    // Mindlin law; here every lane is independent (outputs indexed by q alone).
#pragma GCC ivdep
    for (int q = 0; q < n_padded; ++q) {
      const int m = touch[q];
      const int i = ci[m], j = cj[m];
      touch_i[q] = i, touch_j[q] = j;
      const double ri = blocks.of(i), rj = blocks.of(j), reach = ri + rj;
      ContactGeometry g = pair_geometry(cdx[m], cdy[m], cr2[m], reach);
      g.sqrt_delta = std::sqrt(g.delta);
      const double dvx = v[2 * i] - v[2 * j], dvy = v[2 * i + 1] - v[2 * j + 1];
      set_normal_rate(g, dvx, dvy);
      double s_trial = 0;
      if constexpr (Law::has_history) {
        set_slip(g, ri, rj, dvx, dvy, w[i], w[j]);
        s_trial = cs[m] + h * g.vt;
      }
      const PairForce f = law_.evaluate(g, s_trial);
      // F on i = fn n + ft t with t = (-n_y, n_x); the opposite on j.
      fx[q] = f.fn * g.nx - f.ft * g.ny;
      fy[q] = f.fn * g.ny + f.ft * g.nx;
      if constexpr (Law::has_history) {
        if constexpr (History) hist[q] = f.history;
        if constexpr (Rates) vt[q] = g.vt;
        // Torque of F_t t applied at the contact point: arm -l_i n on i, +l_j n on j; both
        // give tau = -l F_t (same sign on the two disks).
        ti[q] = -g.li * f.ft;
        tj[q] = -g.lj * f.ft;
      }
      if constexpr (Own) {
        vir[q] = g.r * f.fn;
        ov[q] = g.delta / reach;
      }
    }
    if constexpr ((History || Rates) && Own)
      for (int q = 0; q < n; ++q) {
        const std::size_t k = pair_of(c.touch[q]);
        if constexpr (History) s_out[k] = c.history[q];
        if constexpr (Rates) vt_out[k] = c.slip_rate[q];
      }
    return n;
  }

  // The loop compiled for the outputs asked for: slip rates (h = 0), projected histories, and
  // for the inputs: the histories' increment (at h = 0 only).
  template <Image How>
  void evaluate_outputs(const State& state, const PairIndex& index, double h, bool rates,
                        bool history, Forces& out) const {
    if constexpr (Law::has_history) {
      const HistoryStep& step = out.history_step;
      const int increment = step.rate_a ? (step.rate_b ? 2 : 1) : 0;
      if (increment > 0 && !rates) throw std::logic_error("history_step given at h > 0");
      if (rates && history)
        evaluate_with_increment<How, true>(state, index, increment, out);
      else if (rates)
        evaluate_with_increment<How, false>(state, index, increment, out);
      else
        evaluate_owned<How, false, true, 0>(state, index, h, out);
    } else {
      evaluate_owned<How, false, false, 0>(state, index, h, out);
    }
  }
  // An evaluation at h = 0 with slip rates, compiled for each increment of the histories.
  template <Image How, bool History>
  void evaluate_with_increment(const State& state, const PairIndex& index, int increment,
                               Forces& out) const {
    if (increment == 2)
      evaluate_owned<How, true, History, 2>(state, index, 0.0, out);
    else if (increment == 1)
      evaluate_owned<How, true, History, 1>(state, index, 0.0, out);
    else
      evaluate_owned<How, true, History, 0>(state, index, 0.0, out);
  }

  // Each thread t owns the segments [r.start(b, t), r.start(b, t + 1)) of the species blocks b
  // (owned_ranges) and sums its disks' forces itself, with no scratch, going up the index range:
  // for each block, the pairs (i, d) of its disks d whose i lies in the other threads' disks
  // since its last segment (recomputed here, without history or sums: the owner of i computes
  // them too), then its own segment's pairs in list order, adding to j as well when it owns j.
  // Disk d thus receives its terms in increasing pair order, as on one thread (every pair with
  // j == d precedes those with i == d, src/core/pair_index.hpp), so the bits do not depend on
  // the thread count. The virial and overlap sums run over each disk block's own pairs.
  template <Image How, bool Rates, bool History, int Increment>
  void evaluate_owned(const State& state, const PairIndex& index, double h, Forces& out) const {
    const OwnedRanges& r = out.ranges;
    const int threads = r.threads, blocks = static_cast<int>(r.block_start.size()) - 1;
    const Pair* pairs = state.pairs.data();
    const std::int32_t* row = index.row_start.data();
    double* force = out.force.data();
    double* torque = out.torque.data();
    IncomingPairs& in = out.ranges.incoming;
    const bool build_lists = threads > 1 && !in.built;
    const bool prefetch = state.size() >= kPrefetchMinDisks;
    const std::size_t k_end = state.pairs.size();
    const int n_disks = state.size();
    const double *x = state.position.data(), *v = state.velocity.data();
    const double* w = state.omega.data();
    const PairStreams streams = pair_streams<Rates, History, Increment>(state, out);
    if (build_lists) {
      in.ids.resize(threads);
      in.starts.resize(threads);
      in.built = true;
    }
    // Thread t's work; on one thread called directly, outside OpenMP (src/core/threads.hpp).
    const auto owned_part = [&](const int t) {
      Chunk c;
      if (build_lists) build_incoming(r, index, pairs, t, in);
      // t's segments as offsets and lengths, unused blocks empty: j is t's when
      // j - first[b] < length[b] (unsigned) for some b, with no load per pair.
      unsigned first[kMaxSpeciesBlocks] = {}, length[kMaxSpeciesBlocks] = {};
      for (int b = 0; b < blocks; ++b) {
        const int d0 = r.start(b, t), d1 = r.start(b, t + 1);
        first[b] = unsigned(d0), length[b] = unsigned(d1 - d0);
        if (prefetch) { // from memory again in the loop below: zeroed without reading them
          zero_streaming(force + 2 * std::size_t(d0), 2 * std::size_t(d1 - d0));
          zero_streaming(torque + d0, std::size_t(d1 - d0));
        } else {
          for (int d = d0; d < d1; ++d)
            force[2 * d] = force[2 * d + 1] = torque[d] = 0;
        }
      }
      const auto owns = [&first, &length](int j) {
        bool own = false;
        for (int b = 0; b < kMaxSpeciesBlocks; ++b)
          own |= unsigned(j) - first[b] < length[b];
        return own;
      };
      // No barrier: a thread writes only its own disks' forces and sums and reads no other
      // thread's writes (the pairs, the index and the disks' state are read-only here).
      // The pairs (i, d) of own disks d with i in the other threads' disks before block s's
      // segment (in.ids[t], built once per list build by build_incoming, in increasing pair
      // order per disk d), in chunks.
      const auto incoming = [&](int s) {
        const std::int32_t* ks = in.ids[t].data();
        for (int k0 = in.starts[t][s]; k0 < in.starts[t][s + 1]; k0 += kPairChunk) {
          const int count = std::min(kPairChunk, in.starts[t][s + 1] - k0);
          const int n = chunk_terms<How, false, Rates, History, Increment>(
              state, index, h, [ks, k0](int m) { return std::size_t(ks[k0 + m]); }, count, out, c);
          for (int q = 0; q < n; ++q) {
            const int d = c.touch_j[q];
            force[2 * d] -= c.fx[q];
            force[2 * d + 1] -= c.fy[q];
            if constexpr (Law::has_history) torque[d] += c.torque_j[q];
          }
        }
      };
      for (int s = 0; s < blocks; ++s) {
        const int d0 = r.start(s, t), d1 = r.start(s, t + 1);
        if (threads > 1) incoming(s);
        for (int q0 = d0; q0 < d1; q0 += kDiskBlock) {
          BlockSums sums;
          const int q1 = std::min(d1, q0 + kDiskBlock);
          // The index's row starts of the block four on (the hardware misses them: one line per
          // block, between the streams of the pairs).
          if (prefetch) __builtin_prefetch(row + std::min(q1 + 4 * kDiskBlock, n_disks));
          for (std::size_t k0 = row[q0]; k0 < std::size_t(row[q1]); k0 += kPairChunk) {
            const int count = static_cast<int>(std::min<std::size_t>(kPairChunk, row[q1] - k0));
            if (prefetch) {
              // Local copies: through the lambda's references GCC reloads them per pair.
              const Pair* __restrict pp = pairs;
              const double *px = x, *pv = v, *pw = w;
              double *pf = force, *pt = torque;
              const std::size_t s0 = k0 + kStreamAhead, s1 = std::min(k_end, s0 + count);
              for (int a = 0; a < streams.count; ++a) { // the chunks' ranges tile the streams
                const char* base = streams.base[a];
                const std::size_t size = streams.bytes[a];
                if (a < streams.reads)
                  for (std::size_t b = s0 * size; b < s1 * size; b += 64)
                    __builtin_prefetch(base + b);
                else
                  for (std::size_t b = s0 * size; b < s1 * size; b += 64)
                    __builtin_prefetch(base + b, 1);
              }
              const std::size_t k1 = std::min(k_end, k0 + kPrefetchAhead + count);
              for (std::size_t k = k0 + kPrefetchAhead; k < k1; ++k) {
                const std::size_t j = std::size_t(pp[k].j);
                __builtin_prefetch(px + 2 * j);
                __builtin_prefetch(pv + 2 * j);
                __builtin_prefetch(pw + j);
                __builtin_prefetch(pf + 2 * j, 1);
                __builtin_prefetch(pt + j, 1);
              }
            }
            const int n = chunk_terms<How, true, Rates, History, Increment>(
                state, index, h, [k0](int m) { return k0 + m; }, count, out, c);
            for (int q = 0; q < n; ++q) {
              const int i = c.touch_i[q], j = c.touch_j[q];
              force[2 * i] += c.fx[q];
              force[2 * i + 1] += c.fy[q];
              if constexpr (Law::has_history) torque[i] += c.torque_i[q];
              if (threads == 1 || owns(j)) { // one thread owns every disk
                force[2 * j] -= c.fx[q];
                force[2 * j + 1] -= c.fy[q];
                if constexpr (Law::has_history) torque[j] += c.torque_j[q];
              }
              sums.virial += c.virial[q];
              ++sums.contacts;
              if (c.overlap[q] > sums.max_overlap) { // deepest so far
                sums.max_overlap = c.overlap[q];
                sums.max_i = i;
                sums.max_j = j;
              }
            }
          }
          out.block_sums[r.sum_slot(s, q0)] = sums;
        }
      }
    };
    for_each_part(threads, owned_part);
  }

  // The arrays indexed by pair that an evaluation streams through: its base and bytes per pair,
  // those read first, then those written. (No image shifts: none are stored in a state large
  // enough for the prefetch, src/core/pair_index.hpp.)
  struct PairStreams {
    const char* base[6];
    std::size_t bytes[6];
    int reads = 0, count = 0;
    void add(const void* p, std::size_t size) {
      base[count] = static_cast<const char*>(p), bytes[count++] = size;
    }
  };
  template <bool Rates, bool History, int Increment>
  static PairStreams pair_streams(const State& state, const Forces& out) {
    PairStreams s;
    s.add(state.pairs.data(), sizeof(Pair));
    if constexpr (Law::has_history) {
      s.add(state.history.data(), sizeof(double));
      if constexpr (Increment >= 1) s.add(out.history_step.rate_a, sizeof(double));
      if constexpr (Increment == 2) s.add(out.history_step.rate_b, sizeof(double));
    }
    s.reads = s.count;
    if constexpr (History) s.add(out.history.data(), sizeof(double));
    if constexpr (Rates) s.add(out.slip_rate.data(), sizeof(double));
    return s;
  }

  // Pairs set from outside (a file, a copy) get their index here; the list builds its own.
  void index_pairs_set_from_outside(State& state) const {
    if (!state.pair_index.matches(state.size(), state.pairs))
      build_pair_index(state.pairs, state.position, box_, images_hold(), state.pair_index);
  }

  Law law_;
  std::optional<NeighbourList> list_;
  OwnedRanges check_owners_; // the list check's split (refresh_pairs)
  double inv_lx_ = 1 / box_.lx, inv_ly_ = 1 / box_.ly;
};

} // namespace granudiff
