#pragma once
// Test helpers for tests/test_tile.cpp and tests/test_reorder.cpp: a prepared packing with
// velocities and spins (so that damping and slip terms take part), and the model's forces on a
// packing record, the pair list rebuilt from scratch (the record's histories merged onto it).
#include "models/make_model.hpp"
#include "src/io/packing_file.hpp"
#include "src/protocols/compress.hpp"
#include "src/scene/scene.hpp"

#include <cmath>
#include <string>

namespace granudiff::testing {

inline Scene jammed_scene(int n, double phi, std::uint64_t seed) {
  const std::string text = "[system]\nn = " + std::to_string(n) + "\nphi = " + std::to_string(phi) +
                           "\n[run]\nseed = " + std::to_string(seed) + "\n";
  return parse_scene(text, {}, "packing test", ScenePurpose::prepare);
}

// Deterministic velocities and spins of order 1 (a smooth function of the disk index).
inline void set_motion(PackingRecord& p) {
  const int n = static_cast<int>(p.position.cols());
  p.velocity.resize(2, n);
  p.omega.resize(n);
  for (int i = 0; i < n; ++i) {
    p.velocity(0, i) = std::sin(1.3 * i + 0.2);
    p.velocity(1, i) = std::cos(0.7 * i + 1.1);
    p.omega[i] = 2 * std::sin(0.37 * i);
  }
}

inline State state_of(const PackingRecord& p) {
  State s;
  s.position = p.position;
  s.velocity = p.velocity.size() ? p.velocity : Eigen::Array2Xd::Zero(2, p.position.cols());
  s.omega = p.omega.size() ? p.omega : Eigen::ArrayXd::Zero(p.position.cols());
  s.pairs = p.pairs;
  s.history = p.history;
  return s;
}

// Forces of `p` under `scene`'s contact law (no agitation) at history step h; the state after
// the list rebuild is returned in `state` (its pairs and merged histories).
inline Forces forces_of(const Scene& scene, const PackingRecord& p, double h, State& state) {
  auto model = make_model(scene.model_params(), Box{p.lx, p.ly, true}, false);
  state = state_of(p);
  model->refresh_pairs(state);
  Forces f;
  model->evaluate(state, h, f);
  return f;
}

} // namespace granudiff::testing
