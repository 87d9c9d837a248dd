#pragma once
// The per-disk updates shared by the Verlet family (verlet, baoab, gjf), one pass over the disks
// each, threaded (every disk's update is independent, so any thread count gives the same bits):
//   half_kick:            v += (h/2) F / m,   w += (h/2) tau / I
//   half_kick_and_drift:  the same, then x += h v (with the kicked v), counting the disks beyond
//                         the neighbour list's skin check on the way
//   half_kick_and_agitation: the same bits as half_kick then apply_agitation (models/
//     agitation.hpp), the velocities' half kick done in the agitation's pass over the disks
#include "models/agitation.hpp"
#include "models/model.hpp"
#include "src/core/particles.hpp"
#include "src/core/state.hpp"
#include "src/core/threads.hpp"

namespace granudiff {

namespace detail {
inline void spin_half_kicks(double* __restrict w, const double* __restrict torque,
                            const double* __restrict inv_inertia, double half, int first,
                            int last) {
  for (int i = first; i < last; ++i)
    w[i] += torque[i] * inv_inertia[i] * half;
}

// With Drift, returns the count of disks beyond `check` at their new positions (0 when
// check.reference is null).
template <bool Drift>
inline long kick_pass(State& s, const Particles& p, const Forces& f, double h,
                      const SkinCheck& check = {}) {
  const int n = s.size();
  const double half = 0.5 * h;
  double* __restrict x = s.position.data();
  double* __restrict v = s.velocity.data();
  double* __restrict w = s.omega.data();
  const double* __restrict force = f.force.data();
  const double* __restrict torque = f.torque.data();
  const double* __restrict inv_mass = p.inv_mass.data();
  const double* __restrict inv_inertia = p.inv_inertia.data();
  long beyond = 0;
  // On the disks' owners of the pair loop that computed f (src/core/pair_index.hpp). Restrict
  // pointers and the kicked velocity held in a local let the compiler vectorise the drift too.
  for_owned_disks(f.ranges, n, [=, &beyond](int first, int last) {
    long count = 0;
    for (int i = first; i < last; ++i) {
      const double vx = v[2 * i] + (force[2 * i] * inv_mass[i]) * half;
      const double vy = v[2 * i + 1] + (force[2 * i + 1] * inv_mass[i]) * half;
      v[2 * i] = vx;
      v[2 * i + 1] = vy;
      if constexpr (Drift) {
        x[2 * i] += h * vx;
        x[2 * i + 1] += h * vy;
        if (check.reference) count += check.beyond(x, i); // refresh's own test
      }
    }
    spin_half_kicks(w, torque, inv_inertia, half, first, last);
    if (count > 0) {
#pragma omp atomic
      beyond += count;
    }
  });
  return beyond;
}

// Verlet's second half kick, for the agitation's pass (models/agitation.hpp, kick_loop): the
// velocity of each disk, then the spins of each segment; the expressions of kick_pass.
struct FusedHalfKick {
  double* w;
  const double* force;
  const double* torque;
  const double* inv_mass;
  const double* inv_inertia;
  double half;
  void velocity(int i, double& vx, double& vy) const {
    vx = vx + (force[2 * i] * inv_mass[i]) * half;
    vy = vy + (force[2 * i + 1] * inv_mass[i]) * half;
  }
  void segment(int first, int last) const {
    spin_half_kicks(w, torque, inv_inertia, half, first, last);
  }
};
} // namespace detail

inline void half_kick(State& s, const Particles& p, const Forces& f, double h) {
  detail::kick_pass<false>(s, p, f, h);
}

// Returns the count of disks beyond `check` at their new positions (model.skin_check, taken
// before the drift: models/model.hpp), 0 when check.reference is null.
inline long half_kick_and_drift(State& s, const Particles& p, const Forces& f, double h,
                                const SkinCheck& check = {}) {
  return detail::kick_pass<true>(s, p, f, h, check);
}

// The same bits as half_kick then apply_agitation, in one pass over the disks instead of two.
inline void half_kick_and_agitation(State& s, const Particles& p, const Forces& f, double h,
                                    const Agitation& a) {
  const detail::FusedHalfKick kick{s.omega.data(),    f.force.data(),       f.torque.data(),
                                   p.inv_mass.data(), p.inv_inertia.data(), 0.5 * h};
  detail::kick_loop<detail::KickOutput::accumulate>(a, p.inv_mass, s.step, std::sqrt(a.Gamma * h),
                                                    std::exp(-a.gamma * h), s.velocity, &f.ranges,
                                                    kick);
}

} // namespace granudiff
