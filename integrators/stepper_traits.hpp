#pragma once
// What each stepper claims of itself, in its registry row (StepperRow, in the stepper's own
// .cpp): where it breaks (read by the run layer's stability check)
// and the orders and invariants the verification tests assert (tests/problems/steppers.hpp reads
// them, and states the independent references they are checked against). README "Steppers",
// "Stability".
namespace granudiff {

// An observable whose continuum error is below the statistics of test_stochastic_orders: only
// its exact discrete value is checked there (the row says why in `unresolved`).
constexpr int kWeakUnresolved = -1;

// Weak orders of test_stochastic_orders (0: exact at every h).
struct WeakOrders {
  int v2, corr, diffusion;     // free disk: <v^2>, <v(0) v(t)>, D
  int x2_trap, v2_trap;        // harmonic trap: <x^2>, <v^2>
  const char* unresolved = ""; // why an order is kWeakUnresolved
};

// Deterministic order on oblique frictional impacts without damping
// (test_stepper_deterministic): asserted as order +- 0.3, or as a lower bound (at_least), or
// not at all (order 0, with the reason); `asymptotic`: reached only at small steps, asserted in
// the sticking impact over the test's asymptotic steps (the sliding impact then only has to
// converge, with the reason).
struct TangentialOrder {
  double order = 0;
  bool at_least = false;
  const char* reason = "";
  bool asymptotic = false;
};

// Fitted orders of two-disk impacts (test_deterministic_orders): head-on elastic and damped
// within 0.3, oblique sliding at least frictional_min - 0.3; elastic_at_least: the elastic
// slope only as a lower bound (no clean power law).
struct CollisionOrders {
  double elastic, damped, frictional_min;
  bool elastic_at_least = false;
};

struct StepperTraits {
  // Largest stable dt / t_c (t_c the Hertz collision time, integrators/stability_limits.hpp):
  // the smallest over the head-on scenes at relative speed 40 with gamma_n = 0 and 5, at
  // Kn = 2e5 and 2e7, measured by `studies/stability/run --quick`
  // (studies/stability/limits-quick.csv).
  double stability_limit;
  // Global order of the deterministic scheme for smooth forces (arkode: the default table's).
  double order;
  // Without agitation symplectic and time-symmetric: angular momentum exact to rounding, no
  // energy drift.
  bool symplectic;
  CollisionOrders collision;
  TangentialOrder tangential;
  WeakOrders weak;
};

// The tangential order of the half-step-velocity schemes, shared by their rows:
// verlet, baoab and gjf (Verlet bit for bit without agitation): the slip rate from half-step
// velocities makes them first order asymptotically. Measured (test_stepper_deterministic):
// sticking local slopes 1.9 over dt = 2.56e-4 .. 3.2e-5, falling to 0.96 .. 1.00 over
// dt = 2e-6 .. 2.5e-7 (asserted there); sliding slopes erratic (6.8 .. 0.9) down to the
// reference's floor (~1e-9) at dt ~ 4e-6.
inline constexpr TangentialOrder kHalfStepTangential{
    1, false,
    "sliding: errors erratic (pre-asymptotic slopes 6.8 .. 0.9) down to the reference's floor: "
    "only convergence is asserted",
    true};

} // namespace granudiff
