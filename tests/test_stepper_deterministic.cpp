// Deterministic orders of the steppers on frictional oblique two-disk collisions without
// agitation and without normal damping: the tangential history with its Coulomb cap is then the
// only non-smooth ingredient. (With normal damping the force jumps from 0 to gamma_n |v_n| at
// contact onset, and every fixed-step scheme is first order there, with an error of order
// gamma_n |v_n| h / m_eff per collision that depends on where in the step the contact begins.)
// Reference: stepper heun at dt = 4e-7 (about 4e4 steps per contact); for the asymptotic steps
// dt = 2e-6 .. 2.5e-7 (rows with `asymptotic`, sticking impact) heun at dt = 1e-7, which differs
// from heun at 4e-7 by 1.9e-9, below a fifth of the smallest error there (1.0e-8), so that the
// fitted order is biased by less than 0.1.
// Error: |(v_0, v_1, w_0, w_1) - reference| after separation. Every registered stepper; what is
// asserted of its order is its row's `tangential` in tests/problems/steppers.hpp (and every
// stepper must converge: the error at the smallest step below that at the largest).
#include "models/model.hpp"
#include "tests/problems/steppers.hpp"
#include "tests/problems/two_disk.hpp"

#include <catch2/catch.hpp>

#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

using namespace granudiff;
using namespace granudiff::test;

namespace {

Eigen::VectorXd after_collision(TwoDisk p, const std::string& stepper, double dt) {
  p.stepper = stepper;
  p.dt = dt;
  Simulation sim = build_simulation(p.scene());
  const Collision c = collide(sim, 10'000'000);
  REQUIRE(c.separated);
  Eigen::VectorXd out(6);
  out << sim.state.velocity(0, 0), sim.state.velocity(1, 0), sim.state.velocity(0, 1),
      sim.state.velocity(1, 1), sim.state.omega[0], sim.state.omega[1];
  return out;
}

double slope(const std::vector<double>& h, const std::vector<double>& e) {
  return std::log(e.front() / e.back()) / std::log(h.front() / h.back());
}

} // namespace

TEST_CASE(
    "Deterministic orders with tangential history and Coulomb cap (sticking and gross "
    "sliding oblique impacts with gamma_n = 0): each stepper's traits row (heun >= 1.7 - euler "
    "1 +- 0.3) - reference heun at dt = 4e-7",
    "[stepper][deterministic]") {
  const std::vector<double> steps = {2.56e-4, 1.28e-4, 6.4e-5, 3.2e-5};
  const std::vector<double> asymptotic_steps = {2e-6, 1e-6, 5e-7, 2.5e-7};
  for (int sliding = 0; sliding < 2; ++sliding) {
    TwoDisk p;
    p.gamma_n = 0.0;
    p.x1 = {10.3, 10.2};
    p.v0 = {1.0, 0.5};
    p.v1 = {-1.0, 0.0};
    p.w0 = sliding ? 3.0 : 0.0; // |v_t| / |v_n| = 0.09 (sticks) or 0.75 (slides on the cap)
    const Eigen::VectorXd ref = after_collision(p, "heun", 4e-7);
    const Eigen::VectorXd fine_ref = sliding ? ref : after_collision(p, "heun", 1e-7);
    {
      // Where the Coulomb cap binds: |F_t| = mu F_n with F = fn n + ft t on disk 0.
      TwoDisk q = p;
      q.stepper = "heun";
      q.dt = 6.4e-5;
      Simulation sim = build_simulation(q.scene());
      long touching = 0, capped = 0;
      Forces f;
      collide(sim, 100000, [&](const Simulation& s) {
        s.model->evaluate(s.state, 0.0, f);
        if (f.contacts == 0) return;
        const Eigen::Vector2d d = s.state.position.col(0) - s.state.position.col(1);
        const Eigen::Vector2d n = d.normalized(), t(-n.y(), n.x());
        const Eigen::Vector2d F = f.force.col(0);
        const double fn = F.dot(n), ft = F.dot(t);
        CHECK(std::abs(ft) <= 0.1 * fn * (1 + 1e-12));
        ++touching;
        capped += std::abs(ft) >= 0.1 * fn * (1 - 1e-9);
      });
      std::printf("%s: Coulomb cap binding in %ld of %ld contact steps\n",
                  sliding ? "sliding" : "sticking", capped, touching);
      INFO("cap binding in " << capped << " of " << touching << " contact steps");
      if (sliding)
        CHECK(capped == touching);
      else
        CHECK(capped < touching / 2);
    }
    for (const auto& name : steppers_under_test()) {
      const TangentialOrder expected = traits(name).tangential;
      const bool asymptotic = expected.asymptotic && !sliding;
      const auto& dts = asymptotic ? asymptotic_steps : steps;
      std::vector<double> errors;
      for (double dt : dts)
        errors.push_back((after_collision(p, name, dt) - (asymptotic ? fine_ref : ref)).norm());
      const double s = slope(dts, errors);
      std::printf("%s %-6s errors %.2e .. %.2e  order %.2f%s\n", sliding ? "sliding " : "sticking",
                  name.c_str(), errors.front(), errors.back(), s,
                  asymptotic ? " (asymptotic steps)" : "");
      INFO(name << (sliding ? " sliding" : " sticking") << ": order " << s);
      if (expected.order == 0 || (expected.asymptotic && sliding))
        std::printf("  %s: order not asserted (%s)\n", name.c_str(), expected.reason);
      else if (expected.at_least)
        CHECK(s >= expected.order);
      else
        CHECK(std::abs(s - expected.order) <= 0.3);
      CHECK(errors.back() < errors.front()); // every stepper converges to the same collision
    }
  }
}
