#pragma once
// Two-disk collision problems shared by the verification tests: build a scene for a pair of
// disks (disk 0 small, disk 1 large unless radii are given), step it until the contact has begun
// and ended, and record what the analytic references are stated in.
#include "src/run/run_scene.hpp"
#include "src/scene/scene.hpp"

#include <array>
#include <cmath>
#include <functional>
#include <sstream>
#include <string>

namespace granudiff::test {

struct TwoDisk {
  std::string normal = "hertz"; // contact.normal
  double kn = 2e5, kt = 2e5, mu = 0.1, gamma_n = 0.0;
  double r_small = 0.5, r_large = 0.7;
  std::array<double, 2> box{20.0, 20.0};
  bool periodic = false;
  std::array<double, 2> x0{9.0, 10.0}, x1{10.3, 10.0}; // disk 0, disk 1 centres
  std::array<double, 2> v0{0.0, 0.0}, v1{0.0, 0.0};
  double w0 = 0.0, w1 = 0.0;
  std::string stepper = "verlet";
  double dt = 1e-6;

  Scene scene() const {
    std::ostringstream t;
    t.precision(17);
    t << "[system]\nn = 2\nradii = [" << r_small << ", " << r_large << "]\nbox = [" << box[0]
      << ", " << box[1] << "]\nperiodic = " << (periodic ? "true" : "false") << "\n"
      << "[contact]\nnormal = \"" << normal << "\"\nkn = " << kn << "\nkt = " << kt
      << "\nmu = " << mu << "\ngamma_n = " << gamma_n << "\n[initial]\nposition = [[" << x0[0]
      << ", " << x0[1] << "], [" << x1[0] << ", " << x1[1] << "]]\nvelocity = [[" << v0[0] << ", "
      << v0[1] << "], [" << v1[0] << ", " << v1[1] << "]]\nomega = [" << w0 << ", " << w1 << "]\n"
      << "[integrator]\nstepper = \"" << stepper << "\"\ndt = " << dt << "\n[run]\nsteps = 0\n";
    return parse_scene(t.str(), {}, "two-disk test");
  }
};

// Surface gap R_0 + R_1 - |x_0 - x_1| (minimum image in a periodic box): negative when touching.
inline double gap(const Simulation& sim) {
  double dx = sim.state.position(0, 0) - sim.state.position(0, 1);
  double dy = sim.state.position(1, 0) - sim.state.position(1, 1);
  const Box& b = sim.model->box();
  if (b.periodic) minimum_image<true>(b, dx, dy);
  const auto& r = sim.model->particles().radius;
  return std::sqrt(dx * dx + dy * dy) - r[0] - r[1];
}

struct Collision {
  double t_start = NAN, t_end = NAN; // contact onset and end, linear interpolation of the gap
  double max_overlap = 0;
  long steps = 0;
  bool separated = false;
};

// Steps until the disks have touched and separated again (or max_steps). `each_step` runs after
// every step, for per-step checks such as the Coulomb cap.
inline Collision collide(Simulation& sim, long max_steps,
                         const std::function<void(const Simulation&)>& each_step = {}) {
  Collision c;
  double g_prev = gap(sim), t_prev = sim.state.time;
  bool touching = g_prev < 0;
  for (long k = 0; k < max_steps; ++k) {
    sim.stepper->step(sim.state, *sim.model);
    ++c.steps;
    if (each_step) each_step(sim);
    const double g = gap(sim), t = sim.state.time;
    c.max_overlap = std::max(c.max_overlap, -g);
    if (!touching && g < 0) {
      touching = true;
      c.t_start = t_prev + (t - t_prev) * g_prev / (g_prev - g);
    } else if (touching && g >= 0) {
      c.t_end = t_prev + (t - t_prev) * g_prev / (g_prev - g);
      c.separated = true;
      return c;
    }
    g_prev = g;
    t_prev = t;
  }
  return c;
}

} // namespace granudiff::test
