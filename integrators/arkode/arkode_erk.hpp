#pragma once
// ARKODE ERKStep (SUNDIALS 6.4) with operator-split kicks (stepper "arkode"): the
// high-accuracy deterministic reference, not the production workhorse.
//
// Scheme. y = (x [2N], v [2N], w [N], s [P]) with the deterministic right-hand side
//   x' = v,   v' = F(x, v, w, s) / m - gamma v,   w' = tau(x, v, w, s) / I,   s' = v_t(x, v, w)
// (F, tau from evaluate(y, h = 0), which uses the history projected on the Coulomb cap; v_t = 0
// for pairs not touching; gamma = 0 without [agitation]). Phi_dt is one explicit Runge-Kutta
// step of size dt of the table integrator.table (integrator.adaptive = false), or ARKODE's
// error-controlled steps over dt (adaptive = true: rtol, atol; internal steps never longer
// than dt). After every accepted step (ERKStepSetPostprocessStepFn) the histories are projected:
// s <- Proj_cap(s), and s = 0 for pairs not touching, which erases the history on separation.
// A kick K(c): v <- v + c sqrt(Gamma dt) R^n / m, with R^n the unit kick of step n
// (models/agitation.hpp), after which the histories are projected again (a kick changes v_n,
// so the damping part of F_n and the cap):
//   lie (default):  y^{n+1} = K(1) Phi_dt y^n
//   strang:         y^{n+1} = K(1/2) Phi_dt K(1/2) y^n    (the same R^n on both sides: the
//                   step's impulse is sqrt(Gamma dt) R^n and the noise path that of every
//                   other stepper)
// A kick is a discontinuity: ARKODE is reset after it (ERKStepReset, no allocation).
// Free disks: lie is exactly the defining AR(1) v <- e^{-gamma dt} v + sqrt(Gamma dt) R / m
// (to the table's accuracy for e^{-gamma dt}); strang gives
// <v^2> = (Gamma / (2 gamma m^2)) (gamma dt / 2) coth(gamma dt / 2), the continuum value to
// O((gamma dt)^2) rather than the project's definition, hence lie is the default.
//
// Orders. Deterministic, fixed step: the table's order q on smooth stretches (measured in
// test_deterministic_orders: heun-euler 2, bogacki-shampine 3, dormand-prince 5, verner 6,
// fehlberg 8; SUNDIALS 6.4 has no Verner 8(7), so "verner" is Verner 6(5) and the eighth-order
// table is Fehlberg 8(7)). A Hertz contact is not smooth: F ~ delta^{3/2} ~ tau^{3/2} after
// onset and before release, which every Runge-Kutta step integrates with a quadrature error
// O(dt^{5/2}); normal damping adds a jump at onset (gamma_n |v_n|) and a kink where the total
// normal force clamps at 0; stick-slip adds kinks. In two-disk scenes ARKODE root finding on
// the gap and on the unclamped normal force (Model::event_functions) restarts the integrator
// at each of these points: the step that found a root is redone up to it, and at onset the
// restart is moved (Newton steps on the gap, then a bridge of a few rounding errors) to just
// inside the contact, so that no stage sees the wrong side of the jump. A collision then
// converges as dt^{min(q, 5/2)} (dormand-prince measured 2.5 elastic and damped); restarting
// does not recover more, because of the tau^{3/2}. Fehlberg's table has an interior stage at
// c = 0 that can fall outside the contact just after onset: with damping its collisions are
// first order. In many-disk scenes contacts are not located: O(dt) per damped onset, O(dt^2)
// per kink. Adaptive: the error controller grades the steps there; the collision error falls
// in proportion to rtol. Internal steps never exceed dt, and a Hertz contact lasts longer the
// more grazing it is (t_c ~ v_n^{-1/5}), so a dt that resolves contacts cannot step over one.
// Stochastic (additive noise): strong order 1 for both; weak order 1 for lie; for strang 2
// with Gaussian kicks while F is linear in v (true between contact events here: damping and
// slip rates are linear in v), else 1 (uniform kicks have the wrong fourth moment; the common
// R misplaces the Laplacian-in-v term of a velocity-nonlinear drift). Derived, not measured;
// the free-disk case is checked through its exact one-step map in test_arkode.
//
// Velocity-dependent forces (normal damping, the slip rate that drives s, background damping)
// are evaluated exactly at every stage value: no half-step velocities, no lagged history.
//
// Cost per macro step, in force evaluations (checked in test_arkode): s for a table of s
// stages (the postprocess hook disables first-same-as-last, which SUNDIALS 6.4 gets wrong for
// tables ending at c = 1, upstream issue 311; the recomputed f(t_{n+1}, y_{n+1}) is the next
// step's first stage), +1 per reset (after kicks), +1 projection per step and +1 per kick in
// frictional scenes. Deterministic frictionless / agitated frictional (lie): heun-euler 2 / 5,
// bogacki-shampine 4 / 7, dormand-prince 7 / 10, verner 8 / 11, fehlberg 13 / 16; verlet: 1.
// Root restarts in two-disk scenes cost a few steps more per contact event.
//
// State vector: a ManyVector of serial vectors that wrap the State's own arrays (N_VMake_Serial
// on position, velocity, omega and history; the last omitted while P = 0): ARKODE writes its
// stage values and its result straight into the State, and the right-hand side evaluates the
// State itself for those. ARKODE also calls it on vectors it owns (its copy of y_n,
// interpolated states); those are copied into a scratch State first (6N + P doubles, cheaper
// than a force evaluation). SUNDIALS 6.4's serial kernels for linear combinations, weighted
// norms and scaling are scalar loops that cost more than the force evaluations; the adapter
// installs equivalent ones the compiler can vectorise. The pair list is refreshed at both ends
// of a macro step and fixed within it (the skin covers a step); a rebuild re-lays out s, so the
// vectors are rebuilt and ARKODE is resized (ERKStepResize) or reset before the next step.
//
// Files (SUNDIALS headers only inside integrators/arkode/): state_vector.{hpp,cpp} the N_Vector
// adapter (StateVector, the vectorisable kernels); erk_core.hpp/.cpp what the parts share (the
// SUNDIALS handles, the State bound during a step, error checks); contact_roots.{hpp,cpp} root
// finding, restarts and contact events in two-disk scenes; arkode_erk.cpp the stepper (right-hand
// side, projection, kicks, the macro step, counters, checkpoints).
//
// Events (take_events): in two-disk scenes every located onset and release of the pair, at the
// instant of zero gap (Newton step on the gap from the restart, exact in free flight), in the
// order found. An observer reduces them (e.g. /collision: t_start = first onset, t_end = first
// release after it, count = number of onsets); counters() holds ARKODE's statistics only.
//
// end_forces(): after a kick in a frictional scene (every agitated frictional step, both
// splittings) the kick's cap projection, which is an evaluation at the returned state itself
// (positions, velocities after the kick, spins, histories; h = 0), unless the final refresh
// rebuilt the list; otherwise one pure evaluation at the returned state into a member (made once
// per step however often it is called, and not counted in force_evaluations()). Either way the
// velocities are the returned ones.
//
// save / load. A checkpoint holds the counters (ERKStep's own cannot be set: the adapter keeps
// offsets), ARKODE's current time t_n (after a root restart it lags State::time by a few ulps)
// and step size, the root directions in force, the events not yet taken, and whether the next
// step of the uninterrupted run resets ARKODE anyway (after a kick or a list rebuild). The first
// step after load() creates ARKODE afresh at that t_n (or at State::time where the uninterrupted
// run resets), which in fixed-step mode is bit for bit the uninterrupted run (tested in
// tests/test_stepper_restart.cpp, many-disk and two-disk with roots): its first stage
// recomputes f(y_n), the same bits as the f(y_n) the uninterrupted run made at the end of its
// last step, and that evaluation is counted once (so force_evaluations() and counters() are the
// uninterrupted run's; the resumed run does one evaluation more than it counts).
// Adaptive mode: the step size is restored, but not ARKODE's error-controller history (the
// errors of the last steps, which the default PID controller reads; SUNDIALS 6.4 has no API to
// set it) nor the first-step growth limit of a fresh integrator. A resumed adaptive run is
// therefore bit for bit exactly where the uninterrupted run resets ARKODE at its next step
// anyway (ERKStepReset clears that history): in agitated scenes after every kick, i.e. at every
// step, except a step that follows a list rebuild which changed the history length, where the
// adapter resizes ARKODE instead (ERKStepResize, which keeps the history). Elsewhere (that
// case, and deterministic adaptive runs, which are never reset between macro steps) the resumed
// run takes other internal steps as soon as the controller history matters and agrees only to
// the error tolerances (measured: 160 agitated disks, one step after a resize, 2e-10 in x, 5e-7
// in v, 2e-6 in w; a two-disk collision 1e-10 in x, 3e-9 in v, event times within 1e-10).
// Making it bitwise would mean resetting ARKODE at every macro step, which would change the
// uninterrupted runs; tests/test_stepper_restart.cpp asserts the bitwise cases and the
// tolerances.
#include "integrators/stepper.hpp"

#include <memory>
#include <string>
#include <vector>

namespace granudiff {

// Names accepted by integrator.table, and the order of each.
const std::vector<std::string>& arkode_table_names();
int arkode_table_order(const std::string& table);

// Throws InputError for an unknown integrator.table, listing the valid ones.
void validate_arkode_options(const StepperOptions& options);

class ArkodeErk final : public Stepper {
public:
  explicit ArkodeErk(const StepperOptions& options);
  ~ArkodeErk() override;
  ArkodeErk(const ArkodeErk&) = delete;
  ArkodeErk& operator=(const ArkodeErk&) = delete;

  void step(State& state, Model& model) override;
  std::string name() const override { return "arkode"; }
  // Right-hand-side evaluations plus cap projections.
  long force_evaluations() const override;
  // integrator/{steps, step_attempts, rhs_evaluations, error_test_failures, projections,
  // resets, root_returns}.
  std::map<std::string, double> counters() const override;
  void save(Archive& out) const override;
  void load(const Archive& in) override;
  const Forces& end_forces(const State& state, const Model& model) override;
  // Contact onset and release of the two-disk pair, located by root finding.
  std::vector<ContactEvent> take_events() override;

private:
  struct Impl; // everything that touches SUNDIALS
  std::unique_ptr<Impl> impl_;
};

} // namespace granudiff
