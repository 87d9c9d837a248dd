#include "integrators/arkode/contact_roots.hpp"

#include "models/contact_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace granudiff::arkode {

int ContactRoots::root_fn(sunrealtype, N_Vector v, sunrealtype* g, void* data) {
  auto* core = static_cast<ErkCore*>(data);
  return core->guarded([&] {
    const std::vector<double>& e = core->event_values(core->view(v));
    g[0] = e[0];
    g[1] = e[1];
  });
}

void ContactRoots::enable() {
  core_.check(ERKStepRootInit(core_.memory(), 2, root_fn), "ERKStepRootInit");
  core_.check(ERKStepSetNoInactiveRootWarn(core_.memory()), "ERKStepSetNoInactiveRootWarn");
}

void ContactRoots::set_directions(const State& state, const std::array<int, 2>* found) {
  const std::vector<double>& e = core_.event_values(state);
  std::array<int, 2> direction{e[0] < 0 ? 1 : -1, e[1] > 0 ? -1 : 1};
  if (found)
    for (int k = 0; k < 2; ++k)
      if ((*found)[k] != 0) direction[k] = -(*found)[k];
  set_directions(direction);
}

void ContactRoots::set_directions(const std::array<int, 2>& direction) {
  direction_ = direction;
  core_.check(ERKStepSetRootDirection(core_.memory(), direction_.data()),
              "ERKStepSetRootDirection");
}

void ContactRoots::save_prev(const State& state, double t) {
  t_prev_ = t;
  pack(state, y_prev_);
}

void ContactRoots::reset_at(double t) {
  core_.check(ERKStepReset(core_.memory(), t, core_.vector()), "ERKStepReset");
  ++resets_;
}

// Integrates from the saved start of the step that found a root to t over the smooth side
// only, root finding off (the root sits at the end). Leaves the State at t.
void ContactRoots::restep_to(State& state, double t) {
  void* m = core_.memory();
  const StepperOptions& o = core_.options();
  unpack(y_prev_, state);
  core_.check(ERKStepRootInit(m, 0, nullptr), "ERKStepRootInit");
  reset_at(t_prev_);
  const double h = t - t_prev_;
  if (h <= ErkCore::tiny_time(t, o.dt)) return;
  if (o.adaptive)
    core_.check(ERKStepSetInitStep(m, h), "ERKStepSetInitStep");
  else
    core_.check(ERKStepSetFixedStep(m, h), "ERKStepSetFixedStep");
  core_.check(ERKStepSetStopTime(m, t), "ERKStepSetStopTime");
  double tret = 0;
  core_.check(ERKStepEvolve(m, t, core_.vector(), &tret, ARK_NORMAL), "ERKStepEvolve");
  if (!o.adaptive) core_.check(ERKStepSetFixedStep(m, o.dt), "ERKStepSetFixedStep");
}

namespace {
// d(gap)/dt of the pair (0, 1).
double gap_rate(const State& s, const Model& model) {
  const Separation d = separation(model.box(), s.position, 0, 1);
  ContactGeometry g = pair_geometry(d.dx, d.dy, d.r2(), 0);
  set_normal_rate(g, s.velocity(0, 0) - s.velocity(0, 1), s.velocity(1, 0) - s.velocity(1, 1));
  return g.vn;
}

ContactEvent event(const State& s, ContactEvent::Kind kind, double time) {
  const Pair& p = s.pairs.at(0);
  return ContactEvent{kind, time, p.i, p.j};
}
} // namespace

// A root at t_root of the step that began at t_prev: redo that step up to the root (so no
// step straddles the non-smooth point), then restart there. Onset needs care, since with
// damping the force jumps there: Newton steps on the gap find t_in, where the disks overlap
// by eta (a few rounding errors of the positions), and t_out, where they are eta apart; the
// step is redone to t_out (every stage before the contact), bridged to t_in, and restarted
// at t_in (every stage after). The bridge costs an impulse error of order eta / delta_max.
// Onset and release are recorded at the instant of zero gap, by a Newton step on the gap from
// the restart (exact in free flight); the event functions are pure, so this changes nothing.
// The Newton steps stay within [t_prev, t_end]: in a grazing contact whose largest overlap is
// below eta the gap never reaches -eta and an unbounded step would leave the macro step.
double ContactRoots::handle_root(State& state, const Model& model, double t_root, double t_end) {
  std::array<int, 2> found{0, 0};
  core_.check(ERKStepGetRootInfo(core_.memory(), found.data()), "ERKStepGetRootInfo");
  ++root_returns_;
  restep_to(state, t_root);
  const bool onset = found[0]<0, release = found[0]> 0;
  if (onset) {
    const double eta = 8 * std::numeric_limits<double>::epsilon() *
                       (state.position.abs().maxCoeff() + model.particles().radius.maxCoeff());
    double rate = gap_rate(state, model);
    for (int k = 0; k < 6 && rate < 0; ++k) {
      const double miss = core_.event_values(state)[0] + eta;
      if (std::abs(miss) <= 0.5 * eta) break;
      t_root = std::clamp(t_root - miss / rate, t_prev_, t_end);
      restep_to(state, t_root);
      rate = gap_rate(state, model);
    }
    if (rate < 0) {
      const double t_in = t_root, t_out = std::max(t_prev_, t_in + 2 * eta / rate);
      restep_to(state, t_out);
      save_prev(state, t_out);
      restep_to(state, t_in);
    }
    const double gap = core_.event_values(state)[0];
    events_.push_back(event(state, ContactEvent::onset, rate < 0 ? t_root - gap / rate : t_root));
  } else if (release) {
    const double gap = core_.event_values(state)[0];
    events_.push_back(event(state, ContactEvent::release, t_root - gap / gap_rate(state, model)));
  }
  enable();
  reset_at(t_root);
  set_directions(state, &found);
  return t_root;
}

void ContactRoots::integrate(State& state, const Model& model, double t0, double t1) {
  void* m = core_.memory();
  double tret = t0, t = t0;
  while (t1 - t > ErkCore::tiny_time(t1, core_.options().dt)) {
    save_prev(state, t);
    core_.check(ERKStepSetStopTime(m, t1), "ERKStepSetStopTime");
    const int flag = ERKStepEvolve(m, t1, core_.vector(), &tret, ARK_ONE_STEP);
    core_.check(flag, "ERKStepEvolve");
    if (flag == ARK_ROOT_RETURN)
      t = handle_root(state, model, tret, t1);
    else if (flag == ARK_TSTOP_RETURN)
      return;
    else
      t = tret;
  }
}

std::vector<ContactEvent> ContactRoots::take() {
  std::vector<ContactEvent> out;
  out.swap(events_);
  return out;
}

} // namespace granudiff::arkode
