#include "integrators/arkode/arkode_erk.hpp"

#include "integrators/arkode/contact_roots.hpp"
#include "integrators/arkode/erk_core.hpp"
#include "integrators/arkode/erk_tables.hpp"
#include "integrators/arkode/resume.hpp"
#include "integrators/arkode/state_vector.hpp"
#include "integrators/arkode_stepper.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

namespace granudiff {

namespace {

// Its registry row (integrators/stepper.hpp: StepperRow): traits (stepper_traits.hpp; the reasons
// in README "Steppers") and factory. Fixed step, the default table (dormand-prince, 5). Root
// restarts in two-disk scenes, so collisions converge as dt^{5/2} (the Hertz tau^{3/2}; tangential
// measured 2.1 sticking, 3.0 sliding). Weak order 1 with the default lie splitting; D exact; the
// trap <x^2> error is O(h^4), below the test's standard errors.
const StepperRow kRow{
    StepperKind::arkode,
    {.stability_limit = 0.901,
     .order = static_cast<double>(arkode_table_order(StepperOptions{}.table)),
     .symplectic = false,
     .collision = {2.5, 2.5, 2.5},
     .tangential = {1.7, true},
     .weak = {1, 1, 0, kWeakUnresolved, 1,
              "trap <x^2> error O(h^4), at most 2.7e-5, below the standard errors (1e-4)"}},
    make_arkode_stepper};

} // namespace

using namespace arkode;

namespace {} // namespace

struct ArkodeErk::Impl : ErkCore {
  const ErkTable table;
  double gamma = 0;         // background damping rate (0 without agitation)
  Forces forces, projected; // rhs (rates only, no histories), project (histories)

  std::int64_t primed_step = -1; // state.step at which ARKODE's y_n is the State
  long builds_seen = -1;
  bool needs_reset = false;     // the State changed behind ARKODE's back (a kick)
  bool rebuilt_at_end = false;  // the last step's final refresh rebuilt the list
  bool resize_next = false;     // ... and changed the history length: the next step resizes
  std::vector<double> returned; // the State as the last step left it (without kicks)

  // Root finding (two-disk scenes).
  bool roots = false;
  ContactRoots contact_roots{*this};

  // Counters (ERKStep's own are read from it, plus `offset` after a resume).
  long rhs_calls = 0, projections = 0;
  long resets = 0; // ERKStepReset and ERKStepResize calls here (ContactRoots counts its own)
  ErkCounts offset;
  std::optional<Resume> resume; // set by load(), used by the next step

  // end_forces(): `projected` holds the evaluation at the returned state when the step's last
  // act was a kick's projection (and the final refresh kept the list); else one into `end`.
  bool projected_at_end = false;
  Forces end;
  std::int64_t end_step = -1;

  explicit Impl(const StepperOptions& o) : ErkCore(o), table(erk_table(o.table)) {
    forces.want_history = false;
  }

  // ---- the model as ARKODE sees it ----------------------------------------------------------

  void rhs(N_Vector v, N_Vector dv) {
    const State& s = view(v);
    model->evaluate(s, 0.0, forces);
    ++rhs_calls;
    const Particles& p = model->particles();
    const int n = s.size();
    Eigen::Map<Eigen::Array2Xd>(part(dv, 0), 2, n) = s.velocity;
    Eigen::Map<Eigen::Array2Xd> acc(part(dv, 1), 2, n);
    acc = forces.force.rowwise() * p.inv_mass.transpose();
    if (gamma > 0) acc -= gamma * s.velocity;
    Eigen::Map<Eigen::ArrayXd>(part(dv, 2), n) = forces.torque * p.inv_inertia;
    if (!s.history.empty())
      std::copy(forces.slip_rate.begin(), forces.slip_rate.end(), part(dv, 3));
  }

  // After each accepted step: histories onto the cap (0 where the disks do not touch).
  void project(N_Vector v) {
    if (state->history.empty()) return; // the hook still runs: it is what fixes issue 311
    const State& s = view(v);
    model->evaluate(s, 0.0, projected);
    ++projections;
    std::copy(projected.history.begin(), projected.history.end(), part(v, 3));
  }

  static Impl* self(void* data) { return static_cast<Impl*>(static_cast<ErkCore*>(data)); }
  static int rhs_fn(sunrealtype, N_Vector v, N_Vector dv, void* data) {
    Impl* s = self(data);
    return s->guarded([&] { s->rhs(v, dv); });
  }
  static int project_fn(sunrealtype, N_Vector v, void* data) {
    Impl* s = self(data);
    return s->guarded([&] { s->project(v); });
  }

  // ---- integrator memory ----------------------------------------------------------------------

  void create(double t0) {
    mem.reset(ERKStepCreate(rhs_fn, t0, y.get(), ctx.get()));
    if (!mem) throw std::runtime_error("ARKODE: ERKStepCreate failed");
    void* m = mem.get();
    ErkCore* core = this;
    check(ERKStepSetErrHandlerFn(m, error_fn, core), "ERKStepSetErrHandlerFn");
    check(ERKStepSetUserData(m, core), "ERKStepSetUserData");
    check(ERKStepSetTableNum(m, table.id), "ERKStepSetTableNum");
    check(ERKStepSetPostprocessStepFn(m, project_fn), "ERKStepSetPostprocessStepFn");
    // Cubic Hermite needs only f at both ends of a step, which ERK has anyway.
    check(ERKStepSetInterpolantDegree(m, 3), "ERKStepSetInterpolantDegree");
    check(ERKStepSetMaxNumSteps(m, 1000000), "ERKStepSetMaxNumSteps");
    if (options_.adaptive) {
      check(ERKStepSStolerances(m, options_.rtol, options_.atol), "ERKStepSStolerances");
      check(ERKStepSetMaxStep(m, options_.dt), "ERKStepSetMaxStep");
      check(ERKStepSetInitStep(m, options_.dt), "ERKStepSetInitStep");
    } else {
      check(ERKStepSetFixedStep(m, options_.dt), "ERKStepSetFixedStep");
    }
    if (roots) {
      contact_roots.enable();
      contact_roots.set_directions(*state);
    }
  }

  // A new layout of y (the history length changed): ARKODE re-clones its vectors from y and
  // keeps its counters.
  void resize() {
    check(ERKStepResize(mem.get(), y.get(), 1.0, state->time, nullptr, nullptr), "ERKStepResize");
    ++resets;
  }

  void reset(double t) {
    if (options_.adaptive) { // start from the last step size, not ARKODE's estimate
      double h = 0;
      check(ERKStepGetCurrentStep(mem.get(), &h), "ERKStepGetCurrentStep");
      if (h > 0)
        check(ERKStepSetInitStep(mem.get(), std::min(h, options_.dt)), "ERKStepSetInitStep");
    }
    check(ERKStepReset(mem.get(), t, y.get()), "ERKStepReset");
    ++resets;
    if (roots) contact_roots.set_directions(*state);
  }

  // ---- one macro step -------------------------------------------------------------------------

  void integrate(double t0, double t1) {
    if (roots) return contact_roots.integrate(*state, *model, t0, t1);
    void* m = mem.get();
    double tret = t0;
    check(ERKStepSetStopTime(m, t1), "ERKStepSetStopTime");
    check(ERKStepEvolve(m, t1, y.get(), &tret, ARK_NORMAL), "ERKStepEvolve");
  }

  // A kick changes v, so also F_n (normal damping) and the cap: the histories are projected
  // again, onto the cap after the kick.
  void kick(const Agitation& a, double fraction) {
    add_kicks(a, model->particles(), state->step, options_.dt, fraction, state->velocity);
    if (!state->history.empty()) {
      model->evaluate(*state, 0.0, projected);
      ++projections;
      std::copy(projected.history.begin(), projected.history.end(), state->history.begin());
      projected_at_end = true;
    }
    needs_reset = true;
  }

  // The first step after load(): ARKODE is created afresh where the uninterrupted run would go
  // on with its own memory, and the counters are made those of the uninterrupted run.
  void create_resumed(const State& s, bool resets_anyway) {
    const Resume& r = *resume;
    const bool at_state_time = r.at_state_time();
    create(at_state_time ? s.time : r.time);
    if (options_.adaptive && r.step_size > 0)
      check(ERKStepSetInitStep(mem.get(), std::min(r.step_size, options_.dt)),
            "ERKStepSetInitStep");
    if (roots && !at_state_time && r.has_directions) contact_roots.set_directions(r.directions);
    offset = r.offset;
    // What the uninterrupted run does here (Resume::uninterrupted_resets): any reset or resize
    // costs it one evaluation f(y_n) in the next ARKODE step. This run creates ARKODE (one
    // evaluation f(y_n)) and resets only for a Strang half kick. Without a reset or resize the
    // uninterrupted run reuses the f(y_n) it made at the end of its last step (before the
    // checkpoint, and counted there): the same evaluation, so it is counted once here too.
    const long uninterrupted = r.uninterrupted_resets(resets_anyway);
    resets += uninterrupted - (resets_anyway ? 1 : 0);
    if (uninterrupted == 0) {
      --offset.rhs_evaluations;
      --rhs_calls;
    }
    resume.reset();
  }

  void step(State& s, Model& md) {
    state = &s;
    model = &md;
    const auto& agitation = md.agitation();
    gamma = agitation ? agitation->gamma : 0.0;
    projected_at_end = false;

    md.refresh_pairs(s); // a no-op unless the State was set from outside; fixed over the step
    const long builds = md.neighbour_builds();
    // First step, or a State set or changed from outside (O(N) to check, cheaper than being
    // wrong: ARKODE would go on from its own copy of y).
    const bool replaced = s.step != primed_step || (!needs_reset && !equals_packed(s, returned));
    bool dirty = needs_reset || replaced || builds != builds_seen;
    if (replaced || builds != builds_seen) {
      scratch.pairs = s.pairs;
      scratch.pair_index = s.pair_index;
      builds_seen = builds;
    }
    const bool strang_kick = agitation && options_.splitting == Splitting::strang;
    if (!mem) {
      // Root finding needs the model's event functions (the gap and, with damping, the clamp).
      roots = s.size() == 2 && event_values(s).size() == 2;
      y.wrap(s, ctx.get());
      if (resume)
        create_resumed(s, strang_kick);
      else
        create(s.time);
      dirty = false;
    } else if (!y.wraps(s)) {
      const bool same = y.same_lengths(s);
      y.wrap(s, ctx.get());
      if (same) {
        dirty = true;
      } else {
        resize();
        dirty = false;
      }
    }

    if (strang_kick) {
      kick(*agitation, 0.5);
      dirty = true;
    }
    if (dirty) reset(s.time);
    needs_reset = false;

    const double t0 = s.time, t1 = s.time + options_.dt;
    integrate(t0, t1);

    projected_at_end = false; // only the final kick's projection is at the returned state
    if (agitation) kick(*agitation, options_.splitting == Splitting::strang ? 0.5 : 1.0);
    s.time = t1;
    ++s.step;
    primed_step = s.step;
    // Refreshed at the end too, like every stepper, so that a rebuilt list belongs to the
    // positions returned; a rebuild re-lays out s, which the next step sees (resize or reset).
    md.refresh_pairs(s);
    rebuilt_at_end = md.neighbour_builds() != builds_seen;
    resize_next = !y.same_lengths(s);
    if (rebuilt_at_end) projected_at_end = false; // its per-pair arrays follow the old list
    if (!needs_reset) pack(s, returned);
  }

  ErkCounts totals() const {
    const ErkCounts c = erk_counts(mem.get());
    return {offset.steps + c.steps, offset.attempts + c.attempts,
            offset.rhs_evaluations + c.rhs_evaluations,
            offset.error_test_failures + c.error_test_failures};
  }

  std::map<std::string, double> counters() const {
    const ErkCounts c = totals();
    std::map<std::string, double> out;
    out["integrator/steps"] = double(c.steps);
    out["integrator/step_attempts"] = double(c.attempts);
    out["integrator/rhs_evaluations"] = double(c.rhs_evaluations);
    out["integrator/error_test_failures"] = double(c.error_test_failures);
    out["integrator/projections"] = double(projections);
    out["integrator/resets"] = double(resets + contact_roots.resets());
    out["integrator/root_returns"] = double(contact_roots.root_returns());
    return out;
  }

  // ---- checkpoints ------------------------------------------------------------------------------

  void save(Archive& out) const {
    const ErkCounts c = totals();
    out.put_ints("arkode.erk_counts",
                 {c.steps, c.attempts, c.rhs_evaluations, c.error_test_failures});
    out.put_ints("arkode.counts", {rhs_calls, projections, resets + contact_roots.resets(),
                                   contact_roots.root_returns()});
    out.put_int("arkode.started", mem ? 1 : 0);
    out.put_int("arkode.would_reset", needs_reset || rebuilt_at_end);
    out.put_int("arkode.would_resize", resize_next);
    double t = 0, h = 0;
    if (mem) {
      ERKStepGetCurrentTime(mem.get(), &t);
      ERKStepGetCurrentStep(mem.get(), &h);
    }
    out.put_real("arkode.time", t);
    out.put_real("arkode.step_size", h);
    out.put_int("arkode.roots", roots);
    const auto& d = contact_roots.directions();
    out.put_ints("arkode.root_directions", {d[0], d[1]});
    std::vector<std::int64_t> kind, pair;
    std::vector<double> time;
    for (const ContactEvent& e : contact_roots.pending()) {
      kind.push_back(e.kind);
      time.push_back(e.time);
      pair.insert(pair.end(), {e.i, e.j});
    }
    out.put_ints("arkode.event_kind", kind);
    out.put_reals("arkode.event_time", time);
    out.put_ints("arkode.event_pair", pair);
  }

  void load(const Archive& in) {
    const auto& e = in.get_ints("arkode.erk_counts");
    const auto& k = in.get_ints("arkode.counts");
    if (e.size() != 4 || k.size() != 4)
      throw std::runtime_error("archive: arkode counters have the wrong size");
    rhs_calls = k[0];
    projections = k[1];
    resets = k[2];
    contact_roots.set_counts(k[3]);
    offset = ErkCounts{e[0], e[1], e[2], e[3]};
    if (in.get_int("arkode.started")) {
      resume = read_resume(in, offset);
    }
    const auto& kind = in.get_ints("arkode.event_kind");
    const auto& time = in.get_reals("arkode.event_time");
    const auto& pair = in.get_ints("arkode.event_pair");
    std::vector<ContactEvent> events;
    for (std::size_t q = 0; q < kind.size(); ++q)
      events.push_back({static_cast<ContactEvent::Kind>(kind[q]), time.at(q),
                        static_cast<int>(pair.at(2 * q)), static_cast<int>(pair.at(2 * q + 1))});
    contact_roots.set_pending(std::move(events));
    // ARKODE itself is created by the next step, from the restored State.
    mem.reset();
    primed_step = -1;
  }

  const Forces& end_forces(const State& s, const Model& md) {
    if (projected_at_end && primed_step == s.step && projected.force.cols() == s.size())
      return projected;
    if (end_step != s.step || end.force.cols() != s.size()) {
      md.evaluate(s, 0.0, end);
      end_step = s.step;
    }
    return end;
  }
};

ArkodeErk::ArkodeErk(const StepperOptions& options) : impl_(std::make_unique<Impl>(options)) {}
ArkodeErk::~ArkodeErk() = default;

void ArkodeErk::step(State& state, Model& model) {
  impl_->step(state, model);
}
long ArkodeErk::force_evaluations() const {
  return impl_->rhs_calls + impl_->projections;
}
std::map<std::string, double> ArkodeErk::counters() const {
  return impl_->counters();
}
void ArkodeErk::save(Archive& out) const {
  impl_->save(out);
}
void ArkodeErk::load(const Archive& in) {
  impl_->load(in);
}
const Forces& ArkodeErk::end_forces(const State& state, const Model& model) {
  return impl_->end_forces(state, model);
}
std::vector<ContactEvent> ArkodeErk::take_events() {
  return impl_->contact_roots.take();
}

std::unique_ptr<Stepper> make_arkode_stepper(const StepperOptions& options) {
  return std::make_unique<ArkodeErk>(options);
}

} // namespace granudiff
