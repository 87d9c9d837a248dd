#pragma once
// The N_Vector adapter of the ARKODE stepper (SUNDIALS headers are included only inside
// integrators/arkode/): RAII handles for the SUNDIALS context and vectors, the state vector
// y = (x, v, w, s) as a ManyVector over a State's own arrays, with vectorisable replacements for
// the serial kernels ARKODE calls most, and the State as one flat array (for copies of y_n).
#include "src/core/state.hpp"

#include <nvector/nvector_manyvector.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <Eigen/Core>
#include <array>
#include <memory>
#include <type_traits>
#include <vector>

namespace granudiff::arkode {

struct ContextFree {
  void operator()(SUNContext c) const { SUNContext_Free(&c); }
};
using Context = std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextFree>;
struct VectorFree {
  void operator()(N_Vector v) const { N_VDestroy(v); }
};
using Vector = std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorFree>;

Context make_context();

// The vector y over a State's own arrays: serial vectors made on position, velocity, omega and
// (when there is any) history, combined in a ManyVector. No copies. Each serial part carries
// the kernels of state_vector.cpp instead of SUNDIALS 6.4's scalar loops for linear
// combinations, weighted norms and scaling, which cost more than the force evaluations.
class StateVector {
public:
  void wrap(State& s, SUNContext ctx);
  // Does y wrap exactly these arrays, with these lengths?
  bool wraps(const State& s) const;
  bool same_lengths(const State& s) const;
  N_Vector get() const { return many_.get(); }

private:
  void add(double* data, Eigen::Index n, SUNContext ctx);

  std::vector<Vector> parts_; // destroyed after many_ (declared first)
  Vector many_;
  std::array<const double*, 4> wrapped_{};
  std::array<Eigen::Index, 4> lengths_{-1, -1, -1, -1};
};

// Part k of a state vector: 0 positions, 1 velocities, 2 spins, 3 histories.
inline double* part(N_Vector y, int k) {
  return N_VGetSubvectorArrayPointer_ManyVector(y, k);
}

// The State's (x, v, w, s) as one flat array, and back (same lengths).
void pack(const State& s, std::vector<double>& out);
void unpack(const std::vector<double>& in, State& s);
// Is the State's (x, v, w, s) exactly `packed`?
bool equals_packed(const State& s, const std::vector<double>& packed);

} // namespace granudiff::arkode
