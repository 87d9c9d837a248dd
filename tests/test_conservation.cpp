// exploratory
#include "tests/problems/steppers.hpp"
#include "tests/problems/two_disk.hpp"
#include <catch2/catch.hpp>
#include <cstdio>
using namespace granudiff;
using namespace granudiff::test;

static double energy(const Simulation& s, bool with_pot) {
  const auto& p = s.model->particles();
  double e = 0;
  for (int i = 0; i < 2; ++i)
    e += 0.5 * p.mass[i] * s.state.velocity.col(i).square().sum() +
         0.5 / p.inv_inertia[i] * s.state.omega[i] * s.state.omega[i];
  if (with_pot) {
    double d = -gap(s);
    if (d > 0) e += 0.4 * s.scene.kn * std::pow(d, 2.5);
  }
  return e;
}

TEST_CASE("explore energy") {
  for (int geom = 0; geom < 2; ++geom)
  for (double base : {20.0, 40.0, 80.0, 160.0, 320.0, 640.0, 1280.0}) {
    TwoDisk p;
    p.mu = 0;
    p.gamma_n = 0;
    p.v0 = {1, 0.3};
    p.v1 = {-1, 0};
    p.x1 = geom ? std::array<double,2>{10.3, 10.8} : std::array<double,2>{10.3, 10.0};
    const double tc = 0.017;
    p.dt = tc / base;
    Simulation s = build_simulation(p.scene());
    const double e0 = energy(s, false);
    double emax = 0;
    auto c = collide(s, 10000000, [&](const Simulation& q) { emax = std::max(emax, std::abs(energy(q, true) - e0)); });
    std::printf("geom %d N %6.0f steps %ld  after %.3e   max %.3e\n", geom, base, c.steps,
                std::abs(energy(s, false) - e0) / e0, emax / e0);
  }
}
