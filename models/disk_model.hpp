#pragma once
// The pair loop of the disk model, compiled once per combination of features that a scene can
// turn on (friction, normal damping, periodicity), so the loop never branches on a feature the
// scene turned off. Pair sources: a fixed single pair for two-disk scenes (no cell list), else a
// Verlet list (models/neighbour_list.hpp).
#include "models/contact_law.hpp"
#include "models/model.hpp"
#include "models/neighbour_list.hpp"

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
      list_->refresh(state, Law::has_history);
    } else if (state.pairs.empty()) { // two-disk scene: one fixed pair
      state.pairs = {{0, 1}};
      if constexpr (Law::has_history) state.history.assign(1, 0.0);
    }
  }

  void set_box(const Box& box) override {
    box_ = box;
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
    out.force.setZero(2, n);
    out.torque.setZero(n);
    if constexpr (Law::has_history) {
      out.history.assign(state.pairs.size(), 0.0);
      out.slip_rate.assign(state.pairs.size(), 0.0);
    }
    out.virial = 0;
    out.contacts = 0;
    out.max_overlap = 0;
    const auto& x = state.position;
    const auto& v = state.velocity;
    const auto& w = state.omega;
    const auto& radius = particles_.radius;

    for (std::size_t k = 0; k < state.pairs.size(); ++k) {
      const Pair& p = state.pairs[k];
      const int i = p.i, j = p.j;
      const auto [dx, dy] = separation<Periodic>(box_, x, i, j);
      const double reach = radius[i] + radius[j];
      const double r2 = dx * dx + dy * dy;
      if (r2 >= reach * reach) continue; // not touching: history stays 0 (erased)

      ContactGeometry g;
      g.r = std::sqrt(r2);
      g.nx = dx / g.r;
      g.ny = dy / g.r;
      g.delta = reach - g.r;
      g.sqrt_delta = std::sqrt(g.delta);
      const double dvx = v(0, i) - v(0, j), dvy = v(1, i) - v(1, j);
      g.vn = dvx * g.nx + dvy * g.ny;
      double s_trial = 0;
      if constexpr (Law::has_history) {
        g.li = radius[i] - 0.5 * g.delta;
        g.lj = radius[j] - 0.5 * g.delta;
        g.vt = (-dvx * g.ny + dvy * g.nx) - (g.li * w[i] + g.lj * w[j]);
        s_trial = state.history[k] + h * g.vt;
      }
      const PairForce f = law_.evaluate(g, s_trial);
      // F on i = fn n + ft t with t = (-n_y, n_x); the opposite on j.
      const double fx = f.fn * g.nx - f.ft * g.ny;
      const double fy = f.fn * g.ny + f.ft * g.nx;
      out.force(0, i) += fx;
      out.force(1, i) += fy;
      out.force(0, j) -= fx;
      out.force(1, j) -= fy;
      if constexpr (Law::has_history) {
        out.history[k] = f.history;
        out.slip_rate[k] = g.vt;
        // Torque of F_t t applied at the contact point: arm -l_i n on i, +l_j n on j; both give
        // tau = -l F_t (same sign on the two disks).
        out.torque[i] -= g.li * f.ft;
        out.torque[j] -= g.lj * f.ft;
      }
      out.virial += g.r * f.fn;
      ++out.contacts;
      out.max_overlap = std::max(out.max_overlap, g.delta / reach);
    }
    note_overlap(out.max_overlap);
  }

  void event_functions(const State& state, std::vector<double>& out) const override {
    out.assign(2 * state.pairs.size(), 1.0);
    const auto& x = state.position;
    const auto& v = state.velocity;
    const auto& radius = particles_.radius;
    for (std::size_t k = 0; k < state.pairs.size(); ++k) {
      const Pair& p = state.pairs[k];
      const auto [dx, dy] = separation<Periodic>(box_, x, p.i, p.j);
      ContactGeometry g{};
      g.r = std::sqrt(dx * dx + dy * dy);
      out[2 * k] = g.r - (radius[p.i] + radius[p.j]);
      if constexpr (Law::can_clamp) {
        // Continued to separated pairs with delta_+ = 0 (the damping term alone), so that
        // neither onset nor release is a sign change of this function.
        g.nx = dx / g.r;
        g.ny = dy / g.r;
        g.delta = std::max(0.0, -out[2 * k]);
        g.sqrt_delta = std::sqrt(g.delta);
        g.vn = (v(0, p.i) - v(0, p.j)) * g.nx + (v(1, p.i) - v(1, p.j)) * g.ny;
        out[2 * k + 1] = law_.unclamped_normal(g);
      }
    }
  }

private:
  Law law_;
  std::optional<NeighbourList> list_;
};

} // namespace granudiff
