#pragma once
// Background damping and random kicks on the translational velocities (never on spins).
//
// Noise convention (README "Agitation"): over a step dt every disk receives the impulse
// sqrt(Gamma dt) R, with R = (R_x, R_y) of zero mean and <R . R> = 1. agitation.noise selects
// the distribution of each component: "uniform" (the seed's bounded noise, the default) on
// [-sqrt(3/2), sqrt(3/2)], or "gaussian" N(0, 1/2). This is the seed's discretisation
// f = sqrt(Gamma/dt) R, taken as the definition; it corresponds to the continuum
// <f_i(t) . f_j(t')> = Gamma delta(t - t') delta_ij (the seed's printed 2 Gamma is a slip).
// The damping -m gamma v is integrated exactly over the step (factor exp(-gamma dt)), so a free
// disk has the stationary <v^2> = Gamma dt / (m^2 (1 - exp(-2 gamma dt))), which tends to
// Gamma / (2 gamma m^2) as dt -> 0, i.e. T = m <v^2> / 2 = Gamma / (4 m gamma).
// Bits: a uniform kick takes two 32-bit uniforms (resolution 2^-32, harmless for a bounded
// kick), so one Philox call (four words) serves two disks: counter (step, disk / 2), words 0-1
// for an even disk and 2-3 for an odd one. Gaussian kicks take one call per disk (53-bit
// uniforms for Box-Muller, whose log needs the fine resolution near 0), counter (step, disk).
#include "src/core/pair_index.hpp"
#include "src/core/particles.hpp"
#include "src/core/rng.hpp"
#include "src/core/threads.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace granudiff {

enum class Noise { uniform, gaussian };

struct Agitation {
  double gamma;
  double Gamma;
  std::uint64_t seed;
  Noise noise = Noise::uniform;
  // Brownian-path refinement for strong-convergence studies (Gaussian noise only): with
  // path_levels = K the unit kick of step n is (1/sqrt(M)) sum_{m<M} G(n M + m), M = 2^K, of
  // the level-0 Gaussian kicks G. A run at dt with K = k and one at dt/2 with K = k - 1 then
  // follow the same Brownian path. 0 (the default) is the plain noise.
  int path_levels = 0;

  // The unit kick R of disk `disk` at step `step`: zero mean, <R . R> = 1, keyed by
  // (seed, kicks stream, step, disk) and nothing else.
  std::array<double, 2> unit_kick(std::int64_t step, int disk) const {
    const CounterRng rng(seed, Stream::kicks);
    if (uniform_pairs()) {
      const auto r = unit_kick_pair(step, disk / 2);
      return disk % 2 == 0 ? std::array<double, 2>{r[0], r[1]} : std::array<double, 2>{r[2], r[3]};
    }
    const std::int64_t m = std::int64_t{1} << path_levels;
    double gx = 0, gy = 0;
    for (std::int64_t k = step * m; k < (step + 1) * m; ++k) {
      // Box-Muller: two N(0, 1/2) components from two uniforms.
      const auto u = rng.uniform2(static_cast<std::uint64_t>(k), static_cast<std::uint32_t>(disk));
      const double radius = std::sqrt(-std::log(u[0]));
      gx += radius * std::cos(2 * M_PI * u[1]);
      gy += radius * std::sin(2 * M_PI * u[1]);
    }
    const double norm = 1.0 / std::sqrt(static_cast<double>(m));
    return {gx * norm, gy * norm};
  }

  // True when kicks come two disks to a Philox call (unit_kick_pair).
  bool uniform_pairs() const { return noise == Noise::uniform && path_levels == 0; }
  // The uniform unit kicks of disks 2q and 2q + 1 at `step`: (R_x, R_y) of 2q, then of 2q + 1.
  std::array<double, 4> unit_kick_pair(std::int64_t step, int q) const {
    const CounterRng rng(seed, Stream::kicks);
    const auto u = rng.uniform4_32(static_cast<std::uint64_t>(step), static_cast<std::uint32_t>(q));
    return {uniform_unit(u[0]), uniform_unit(u[1]), uniform_unit(u[2]), uniform_unit(u[3])};
  }
  // A component of a uniform unit kick from a uniform u in (0, 1): on [-sqrt(3/2), sqrt(3/2)],
  // variance 1/2.
  static double uniform_unit(double u) {
    constexpr double half_width = 1.2247448713915890491; // sqrt(3/2)
    return half_width * (2 * u - 1);
  }

  // Stationary <v^2> of a free disk under this scheme (the reference of the free-disk test).
  double free_v2(double m, double dt) const {
    return Gamma * dt / (m * m * (-std::expm1(-2 * gamma * dt)));
  }
};

// The kick loop, written once for every stepper. With R the unit kicks of step `step`
// (Agitation::unit_kick) and the amplitude A = factor sqrt(Gamma dt), for every disk i and
// component c:
//   add_kicks:    out(c, i) = decay out(c, i) + (A / m_i) R_c    (velocity change of the kick)
//   set_kicks:    out(c, i) =                   (A / m_i) R_c
//   set_impulses: out(c, i) =                    A R_c           (the impulse itself, m-free)
// (A / m_i is computed as A * inv_mass[i]; every stepper's kicks are these values, bit for bit.)
// `factor` is a stepper's share of the step's kick: 1 for a whole kick, 1/2 for a Strang half
// kick, BAOAB's exact-OU factor c; `out` has one column per disk (set_* resize it).
// `fused`: a stepper's own per-disk update done in the same pass (verlet's second half kick).
// With add_kicks, fused.velocity(i, vx, vy) is called once for every disk i on its velocity
// (vx, vy) just before the kick, which then applies to the velocity it leaves; fused.segment(first,
// last) after the kicks of each segment of disks [first, last) (in the same parallel region).
namespace detail {
enum class KickOutput { accumulate, assign, impulse };
struct NothingFused {
  void velocity(int, double&, double&) const {}
  void segment(int, int) const {}
};
template <KickOutput Mode, class Fused = NothingFused>
inline void kick_loop(const Agitation& a, const Eigen::ArrayXd& inv_mass, std::int64_t step,
                      double amplitude, double decay, Eigen::Array2Xd& out,
                      const OwnedRanges* ranges, Fused fused = {}) {
  const int n = static_cast<int>(out.cols());
  double* __restrict o = out.data(); // (x, y) of disk i at 2 i, 2 i + 1
  const double* __restrict im = inv_mass.data();
  auto apply = [=](int i, double rx, double ry) {
    const double scale = Mode == KickOutput::impulse ? amplitude : amplitude * im[i];
    if constexpr (Mode == KickOutput::accumulate) {
      double vx = o[2 * i], vy = o[2 * i + 1];
      fused.velocity(i, vx, vy);
      o[2 * i] = decay * vx + scale * rx;
      o[2 * i + 1] = decay * vy + scale * ry;
    } else {
      o[2 * i] = scale * rx;
      o[2 * i + 1] = scale * ry;
    }
  };
  // Threaded over segments of disks (the pair loop's owners when `ranges` is given,
  // src/core/pair_index.hpp): every kick is keyed by (step, disk) alone, so any thread count and
  // any split give the same bits.
  static const OwnedRanges none;
  const bool pairs = a.uniform_pairs(); // one Philox call for disks 2q and 2q + 1
  for_owned_disks(ranges ? *ranges : none, n, [&](int first, int last) {
    if (!pairs) {
      for (int i = first; i < last; ++i) {
        const auto r = a.unit_kick(step, i);
        apply(i, r[0], r[1]);
      }
      fused.segment(first, last);
      return;
    }
    // kLanes Philox calls at once, for the pairs q0 .. q0 + kLanes - 1 (a block at a segment's
    // edge is computed by both its segments, each applying its own disks).
    constexpr int lanes = CounterRng::kLanes;
    const CounterRng rng(a.seed, Stream::kicks);
    for (int q0 = first / 2 / lanes * lanes; 2 * q0 < last; q0 += lanes) {
      double u[4][lanes];
      rng.uniform4_32_lanes(static_cast<std::uint64_t>(step), static_cast<std::uint32_t>(q0), u);
      if (2 * q0 >= first && 2 * (q0 + lanes) <= last) { // a whole block: a loop over its pairs
        for (int j = 0; j < lanes; ++j) {
          apply(2 * (q0 + j), Agitation::uniform_unit(u[0][j]), Agitation::uniform_unit(u[1][j]));
          apply(2 * (q0 + j) + 1, Agitation::uniform_unit(u[2][j]),
                Agitation::uniform_unit(u[3][j]));
        }
        continue;
      }
      const int i1 = std::min(last, 2 * (q0 + lanes));
      for (int i = std::max(first, 2 * q0); i < i1; ++i) {
        const int j = i / 2 - q0, c = 2 * (i % 2);
        apply(i, Agitation::uniform_unit(u[c][j]), Agitation::uniform_unit(u[c + 1][j]));
      }
    }
    fused.segment(first, last);
  });
}
} // namespace detail

inline void add_kicks(const Agitation& a, const Particles& p, std::int64_t step, double dt,
                      double factor, Eigen::Array2Xd& out, double decay = 1.0,
                      const OwnedRanges* ranges = nullptr) {
  detail::kick_loop<detail::KickOutput::accumulate>(
      a, p.inv_mass, step, factor * std::sqrt(a.Gamma * dt), decay, out, ranges);
}

inline void set_kicks(const Agitation& a, const Particles& p, std::int64_t step, double dt,
                      double factor, Eigen::Array2Xd& out, const OwnedRanges* ranges = nullptr) {
  out.resize(2, p.size());
  detail::kick_loop<detail::KickOutput::assign>(a, p.inv_mass, step,
                                                factor * std::sqrt(a.Gamma * dt), 1.0, out, ranges);
}

inline void set_impulses(const Agitation& a, const Particles& p, std::int64_t step, double dt,
                         Eigen::Array2Xd& out) {
  out.resize(2, p.size());
  detail::kick_loop<detail::KickOutput::impulse>(a, p.inv_mass, step, std::sqrt(a.Gamma * dt), 1.0,
                                                 out, nullptr);
}

// v <- exp(-gamma dt) v + sqrt(Gamma dt) R / m, with R keyed by (seed, kicks, step, disk): the
// agitation step of stepper "verlet".
// `ranges`: the disks' owners in the pair loop, when the stepper has them (Forces::ranges).
inline void apply_agitation(const Agitation& a, const Particles& p, std::int64_t step, double dt,
                            Eigen::Array2Xd& velocity, const OwnedRanges* ranges = nullptr) {
  add_kicks(a, p, step, dt, 1.0, velocity, std::exp(-a.gamma * dt), ranges);
}

} // namespace granudiff
