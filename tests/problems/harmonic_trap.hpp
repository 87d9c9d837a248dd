#pragma once
// Linear Langevin test problems with exact answers, for the stochastic-order tests.
//
// HarmonicTrap is a Model (models/model.hpp) of n independent disks, each in its own harmonic
// trap F = -k x about the origin (k = 0: free disks), with no pairs and no history: every
// column of the state is an independent sample of one Langevin particle,
//   m dv = -k x dt - m gamma v dt + f dt,   <f(t) . f(t')> = Gamma delta(t - t')   (2D total),
// in the convention of models/agitation.hpp: kT = Gamma / (4 m gamma), and per component the
// stationary <x^2> = kT / k, <v^2> = kT / m.
//
// ExactTransition is the exact law of that process over a time h, per component:
// (x, v)(t + h) = E (x, v)(t) + eta, eta ~ N(0, Q), with E = exp(A h), A = [[0, 1], [-k/m, -gamma]]
// and Q = int_0^h exp(A u) G exp(A^T u) du, G = diag(0, Gamma / (2 m^2)) (Van Loan's method),
// and its factorisation eta_v = cv u1, eta_x = cx1 u1 + cx2 u2 (u1, u2 independent N(0, 1)).
// Driven by u1 = the stepper's own normalised Gaussian kick, it couples to the stepper's path.
#include "models/model.hpp"
#include "src/core/particles.hpp"
#include "src/core/state.hpp"

#include <Eigen/Core>
#include <cmath>
#include <optional>

namespace granudiff::test {

class HarmonicTrap final : public Model {
public:
  HarmonicTrap(int n, double mass, double k, std::optional<Agitation> agitation)
      : Model(Particles::binary(n, 0.5, 0.5, mass), Box{1e9, 1e9, false}, agitation), k_(k) {}

  void refresh_pairs(State&) override {}
  void evaluate(const State& state, double, Forces& out) const override {
    out.force = -k_ * state.position;
    out.torque.setZero(state.size());
    out.history.clear();
    out.slip_rate.clear();
    out.virial = 0;
    out.contacts = 0;
    out.max_overlap = 0;
  }
  bool has_history() const override { return false; }
  long neighbour_builds() const override { return 0; }
  // No contacts: no contact energy, and pressures in absolute units (a stiffness of 1).
  double elastic_energy(const State&) const override { return 0; }
  double normal_stiffness() const override { return 1; }
  // No contacts, so no impacts: the stability check finds no pair to ask about.
  ImpactScale impact(double, double) const override { return {NAN, NAN, NAN}; }
  double impact_speed(double, double, double) const override { return NAN; }
  double stiffness_for_overlap(double, double) const override { return NAN; }
  void set_box(const Box& box) override { box_ = box; }
  void save(Archive&) const override {}
  void load(const Archive&) override {}

  double k() const { return k_; }

private:
  double k_;
};

// A state of n disks at rest at the origin (the tests fill in their initial conditions).
inline State origin_state(int n) {
  State s;
  s.position.setZero(2, n);
  s.velocity.setZero(2, n);
  s.omega.setZero(n);
  return s;
}

struct ExactTransition {
  Eigen::Matrix2d E; // exp(A h)
  Eigen::Matrix2d Q; // covariance of the increment, per component
  // eta_v = cv u1, eta_x = cx1 u1 + cx2 u2 with u1, u2 independent N(0, 1).
  double cv, cx1, cx2;

  ExactTransition(double k, double m, double gamma, double Gamma, double h) {
    Eigen::Matrix2d A;
    A << 0, 1, -k / m, -gamma;
    Eigen::Matrix2d G = Eigen::Matrix2d::Zero();
    G(1, 1) = Gamma / (2 * m * m);
    // Van Loan: exp([[-A, G], [0, A^T]] h) = [[., F12], [0, F22]], E = F22^T, Q = F22^T F12.
    Eigen::Matrix4d M = Eigen::Matrix4d::Zero();
    M.topLeftCorner<2, 2>() = -A * h;
    M.topRightCorner<2, 2>() = G * h;
    M.bottomRightCorner<2, 2>() = A.transpose() * h;
    const Eigen::Matrix4d F = expm(M);
    E = F.bottomRightCorner<2, 2>().transpose();
    Q = E * F.topRightCorner<2, 2>();
    Q = 0.5 * (Q + Q.transpose());
    cv = std::sqrt(Q(1, 1));
    cx1 = Q(0, 1) / cv;
    cx2 = std::sqrt(std::max(0.0, Q(0, 0) - cx1 * cx1));
  }

  // Matrix exponential by scaling and squaring of a Taylor series (small matrices, |M| = O(1)).
  static Eigen::Matrix4d expm(const Eigen::Matrix4d& M) {
    int squarings = 0;
    double norm = M.cwiseAbs().rowwise().sum().maxCoeff();
    while (norm > 0.125)
      norm *= 0.5, ++squarings;
    const Eigen::Matrix4d S = M / std::ldexp(1.0, squarings);
    Eigen::Matrix4d term = Eigen::Matrix4d::Identity(), sum = Eigen::Matrix4d::Identity();
    for (int j = 1; j <= 18; ++j) {
      term = term * S / j;
      sum += term;
    }
    for (int j = 0; j < squarings; ++j)
      sum = sum * sum;
    return sum;
  }
};

} // namespace granudiff::test
