#pragma once
// ARKODE ERKStep (SUNDIALS 6.4) with operator-split kicks (stepper "arkode").
//
// Scheme. y = (x [2N], v [2N], w [N], s [P]) with the deterministic right-hand side
//   x' = v,   v' = F(x, v, w, s) / m - gamma v,   w' = tau(x, v, w, s) / I,   s' = v_t(x, v, w)
// (F, tau from evaluate(y, h = 0): the history is projected on the Coulomb cap inside the force;
// gamma = 0 without [agitation]). Phi_dt is one explicit Runge-Kutta step of size dt of the
// table integrator.table (integrator.adaptive = false), or ARKODE's error-controlled steps over
// dt (integrator.adaptive = true: rtol, atol, internal steps never longer than dt). After every
// accepted step the histories are projected on the cap (ERKStepSetPostprocessStepFn):
// s <- Proj_cap(s), 0 for pairs not touching, which also erases the history on separation.
// The kicks K(c): v <- v + c sqrt(Gamma dt) R^n / m (R^n of step n, the noise convention of
// models/agitation.hpp) are split off:
//   lie:    y^{n+1} = K(1) Phi_dt y^n
//   strang: y^{n+1} = K(1/2) Phi_dt K(1/2) y^n      (the same R^n on both sides, so the step's
//           impulse is sqrt(Gamma dt) R^n, as for every other stepper: same noise path)
// A kick is a discontinuity: ARKODE is reset (ERKStepReset, no allocation) after each one.
//
// Orders. Deterministic, fixed step: the table's order q on smooth stretches (heun-euler 2,
// bogacki-shampine 3, dormand-prince 5, verner 6, fehlberg 8; SUNDIALS 6.4 has no Verner 8(7)).
// A Hertz contact is not smooth: F ~ delta^{3/2} ~ tau^{3/2} after onset, so the first step
// after onset and the last before release carry a quadrature error O(dt^{5/2}) that no
// integer-order table removes: a whole collision converges as dt^{min(q, 5/2)}, with a constant
// that depends on where release falls in a step. Normal damping adds a jump (gamma_n |v_n| at
// onset) and a kink (where the total normal force clamps at 0); stick-slip adds kinks. In
// two-disk scenes ARKODE root finding (gap and clamp functions, Model::event_functions)
// restarts the integrator exactly at each of these points, which keeps the collision at
// dt^{min(q, 5/2)}; elsewhere (many disks) each contact event costs O(dt) (the jump) or O(dt^2)
// (a kink). Adaptive: the error controller grades the steps at these points; the error falls
// in proportion to rtol. Stochastic (additive noise): weak order 1 for lie; 2 for strang with
// Gaussian kicks when F is linear in v (true between contact events here: damping and slip
// rates are linear in v), else 1 (uniform kicks have the wrong fourth moment; the common R
// misplaces the Laplacian-in-v term of a velocity-nonlinear drift); strong order 1 for both.
//
// Velocity-dependent forces (normal damping, the slip rate that drives s, background damping)
// are evaluated exactly at every stage value: no half-step velocities, no lagged history.
//
// Cost per macro step, in force evaluations (counted, see test_arkode): fixed step, s stages:
// s + 1 without kicks (the postprocess hook disables "first same as last", which SUNDIALS 6.4
// gets wrong for tables ending at c = 1, upstream issue 311) plus 1 after each reset (kicks),
// plus 1 projection in frictional scenes: heun-euler 3-5, bogacki-shampine 5-7,
// dormand-prince 8-10, verner 9-11, fehlberg 14-16, against 1 for verlet.
//
// State vector: a ManyVector of four serial vectors that wrap the State's own arrays
// (N_VMake_Serial on position, velocity, omega, history): ARKODE writes its stage values and its
// result straight into the State. ARKODE also calls the right-hand side on vectors it owns (its
// copy of y_n, interpolated states); those are copied into a scratch State first (6N + P
// doubles, cheaper than any force evaluation). The pair list is refreshed only at the start of
// a macro step; a rebuild re-lays out s, so the vectors are rebuilt and ARKODE is resized or
// reset there.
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
  // resets, root_returns}; collision/{t_start, t_end, count} once a two-disk contact was found.
  std::map<std::string, double> counters() const override;

private:
  struct Impl; // everything that touches SUNDIALS
  std::unique_ptr<Impl> impl_;
};

} // namespace granudiff
