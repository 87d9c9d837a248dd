#include "integrators/arkode/arkode_erk.hpp"

#include "src/core/errors.hpp"

#include <arkode/arkode_erkstep.h>
#include <nvector/nvector_manyvector.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <limits>
#include <stdexcept>
#include <type_traits>

namespace granudiff {

namespace {

struct Table {
  const char* name;
  ARKODE_ERKTableID id;
  int order;
};

// Every table here ends at c = 1 or is immune; all run with the postprocess hook, which is
// what makes SUNDIALS 6.4 recompute f(t_{n+1}, y_{n+1}) instead of reusing a wrong stage.
constexpr Table kTables[] = {
    {"heun-euler", ARKODE_HEUN_EULER_2_1_2, 2},
    {"bogacki-shampine", ARKODE_BOGACKI_SHAMPINE_4_2_3, 3},
    {"dormand-prince", ARKODE_DORMAND_PRINCE_7_4_5, 5},
    {"verner", ARKODE_VERNER_8_5_6, 6},      // Verner 6(5), 8 stages
    {"fehlberg", ARKODE_FEHLBERG_13_7_8, 8}, // Fehlberg 8(7), 13 stages
};

const Table* find_table(const std::string& name) {
  for (const Table& t : kTables)
    if (name == t.name) return &t;
  return nullptr;
}

std::string join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& k : names)
    out += (out.empty() ? "\"" : ", \"") + k + "\"";
  return out;
}

// RAII for the SUNDIALS handles.
struct ContextFree {
  void operator()(SUNContext c) const { SUNContext_Free(&c); }
};
using Context = std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextFree>;
struct VectorFree {
  void operator()(N_Vector v) const { N_VDestroy(v); }
};
using Vector = std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorFree>;
struct MemoryFree {
  void operator()(void* m) const { ERKStepFree(&m); }
};
using Memory = std::unique_ptr<void, MemoryFree>;

std::string flag_name(int code) {
  char* s = ERKStepGetReturnFlagName(code);
  std::string out = s ? s : "?";
  std::free(s);
  return out;
}

// z = sum_i c_i X_i for serial vectors. SUNDIALS 6.4 ships this as a scalar loop (its arrays
// may alias, and the library is built without alias versioning); it takes more time than the
// force evaluations of a dormand-prince step. This version reads up to four vectors per pass and
// tells the compiler the arrays do not alias; z may only coincide with X[0], as in ARKODE's
// calls (anything else falls back to the library).
int (*library_linear_combination)(int, sunrealtype*, N_Vector*, N_Vector) = nullptr;

int linear_combination(int nvec, sunrealtype* c, N_Vector* X, N_Vector z) {
  for (int i = 1; i < nvec; ++i)
    if (X[i] == z) return library_linear_combination(nvec, c, X, z);
  const sunindextype n = N_VGetLength_Serial(z);
  double* __restrict zd = N_VGetArrayPointer_Serial(z);
  if (X[0] == z) {
    if (c[0] != 1.0)
      for (sunindextype j = 0; j < n; ++j)
        zd[j] *= c[0];
  } else {
    const double* __restrict x = N_VGetArrayPointer_Serial(X[0]);
    for (sunindextype j = 0; j < n; ++j)
      zd[j] = c[0] * x[j];
  }
  int i = 1;
  for (; i + 3 < nvec; i += 4) {
    const double* __restrict a = N_VGetArrayPointer_Serial(X[i]);
    const double* __restrict b = N_VGetArrayPointer_Serial(X[i + 1]);
    const double* __restrict d = N_VGetArrayPointer_Serial(X[i + 2]);
    const double* __restrict e = N_VGetArrayPointer_Serial(X[i + 3]);
    const double ca = c[i], cb = c[i + 1], cd = c[i + 2], ce = c[i + 3];
    for (sunindextype j = 0; j < n; ++j)
      zd[j] += ca * a[j] + cb * b[j] + cd * d[j] + ce * e[j];
  }
  for (; i < nvec; ++i) {
    const double* __restrict a = N_VGetArrayPointer_Serial(X[i]);
    const double ca = c[i];
    for (sunindextype j = 0; j < n; ++j)
      zd[j] += ca * a[j];
  }
  return 0;
}

// sum_j (x_j w_j)^2 with four partial sums (the library's single accumulator does not
// vectorise); ARKODE takes a weighted norm of y_n at every step, even with a fixed step.
sunrealtype weighted_square_sum(N_Vector x, N_Vector w) {
  const sunindextype n = N_VGetLength_Serial(x);
  const double* __restrict xd = N_VGetArrayPointer_Serial(x);
  const double* __restrict wd = N_VGetArrayPointer_Serial(w);
  double s[4] = {0, 0, 0, 0};
  sunindextype j = 0;
  for (; j + 3 < n; j += 4)
    for (int k = 0; k < 4; ++k)
      s[k] += (xd[j + k] * wd[j + k]) * (xd[j + k] * wd[j + k]);
  for (; j < n; ++j)
    s[0] += (xd[j] * wd[j]) * (xd[j] * wd[j]);
  return (s[0] + s[1]) + (s[2] + s[3]);
}
sunrealtype weighted_rms_norm(N_Vector x, N_Vector w) {
  return std::sqrt(weighted_square_sum(x, w) / N_VGetLength_Serial(x));
}

// z = c x (ARKODE copies y and f several times per step with c = 1).
void scale(sunrealtype c, N_Vector x, N_Vector z) {
  const sunindextype n = N_VGetLength_Serial(z);
  const double* xd = N_VGetArrayPointer_Serial(x);
  double* zd = N_VGetArrayPointer_Serial(z);
  if (c == 1.0) {
    if (xd != zd) std::copy(xd, xd + n, zd);
  } else {
    for (sunindextype j = 0; j < n; ++j)
      zd[j] = c * xd[j];
  }
}

// The vector y over a State's own arrays: serial vectors made on position, velocity, omega and
// (when there is any) history, combined in a ManyVector. No copies.
class StateVector {
public:
  void wrap(State& s, SUNContext ctx) {
    many_.reset();
    parts_.clear();
    add(s.position.data(), s.position.size(), ctx);
    add(s.velocity.data(), s.velocity.size(), ctx);
    add(s.omega.data(), s.omega.size(), ctx);
    if (!s.history.empty()) add(s.history.data(), static_cast<sunindextype>(s.history.size()), ctx);
    std::array<N_Vector, 4> raw{};
    for (std::size_t k = 0; k < parts_.size(); ++k)
      raw[k] = parts_[k].get();
    many_.reset(N_VNew_ManyVector(static_cast<sunindextype>(parts_.size()), raw.data(), ctx));
    if (!many_) throw std::runtime_error("ARKODE: N_VNew_ManyVector failed");
    if (N_VEnableFusedOps_ManyVector(many_.get(), SUNTRUE) != 0)
      throw std::runtime_error("ARKODE: N_VEnableFusedOps_ManyVector failed");
    wrapped_ = {s.position.data(), s.velocity.data(), s.omega.data(),
                s.history.empty() ? nullptr : s.history.data()};
    lengths_ = {s.position.size(), s.velocity.size(), s.omega.size(),
                static_cast<Eigen::Index>(s.history.size())};
  }

  bool wraps(const State& s) const {
    return many_ && wrapped_[0] == s.position.data() && wrapped_[1] == s.velocity.data() &&
           wrapped_[2] == s.omega.data() &&
           wrapped_[3] == (s.history.empty() ? nullptr : s.history.data()) && same_lengths(s);
  }
  bool same_lengths(const State& s) const {
    return lengths_[0] == s.position.size() && lengths_[1] == s.velocity.size() &&
           lengths_[2] == s.omega.size() &&
           lengths_[3] == static_cast<Eigen::Index>(s.history.size());
  }
  N_Vector get() const { return many_.get(); }

private:
  void add(double* data, Eigen::Index n, SUNContext ctx) {
    Vector v(N_VMake_Serial(static_cast<sunindextype>(n), data, ctx));
    if (!v) throw std::runtime_error("ARKODE: N_VMake_Serial failed");
    if (N_VEnableFusedOps_Serial(v.get(), SUNTRUE) != 0)
      throw std::runtime_error("ARKODE: N_VEnableFusedOps_Serial failed");
    library_linear_combination = v->ops->nvlinearcombination; // clones copy the ops
    v->ops->nvlinearcombination = linear_combination;
    v->ops->nvwsqrsumlocal = weighted_square_sum;
    v->ops->nvwrmsnorm = weighted_rms_norm;
    v->ops->nvscale = scale;
    parts_.push_back(std::move(v));
  }

  std::vector<Vector> parts_; // destroyed after many_ (declared first)
  Vector many_;
  std::array<const double*, 4> wrapped_{};
  std::array<Eigen::Index, 4> lengths_{-1, -1, -1, -1};
};

double* part(N_Vector y, int k) {
  return N_VGetSubvectorArrayPointer_ManyVector(y, k);
}

} // namespace

const std::vector<std::string>& arkode_table_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const Table& t : kTables)
      out.push_back(t.name);
    return out;
  }();
  return names;
}

int arkode_table_order(const std::string& table) {
  const Table* t = find_table(table);
  return t ? t->order : 0;
}

void validate_arkode_options(const StepperOptions& o) {
  if (!find_table(o.table))
    throw InputError("integrator.table", "\"" + o.table + "\"",
                     "must be one of " + join(arkode_table_names()));
}

struct ArkodeErk::Impl {
  // Declared first, destroyed last: every vector and the integrator memory refer to it.
  Context ctx;
  StateVector y;
  Memory mem;

  StepperOptions options;
  const Table* table;

  // Bound for the duration of step(): the callbacks read them.
  State* state = nullptr;
  const Model* model = nullptr;
  double gamma = 0; // background damping rate (0 without agitation)

  State scratch; // stage values that ARKODE keeps in its own vectors
  Forces forces, projected;
  std::vector<double> events;

  std::int64_t primed_step = -1; // state.step at which ARKODE's y_n is the State
  long builds_seen = -1;
  bool needs_reset = false;     // the State changed behind ARKODE's back (a kick)
  std::vector<double> returned; // the State as the last step left it (without kicks)

  // Root finding (two-disk scenes).
  bool roots = false;
  double t_prev = 0; // start of the internal step in progress, and y there
  std::vector<double> y_prev;

  // Counters.
  long rhs_calls = 0, projections = 0, resets = 0, root_returns = 0, collisions = 0;
  double t_start = NAN, t_end = NAN;

  std::exception_ptr callback_error;
  std::string last_message;

  explicit Impl(const StepperOptions& o) : options(o), table(find_table(o.table)) {
    validate_arkode_options(o);
    SUNContext c = nullptr;
    if (SUNContext_Create(nullptr, &c) != 0 || !c)
      throw std::runtime_error("ARKODE: SUNContext_Create failed");
    ctx.reset(c);
  }

  void check(int code, const char* function) {
    if (callback_error) {
      std::exception_ptr e = callback_error;
      callback_error = nullptr;
      std::rethrow_exception(e);
    }
    if (code < 0)
      throw std::runtime_error(std::string("ARKODE: ") + function + " failed with " +
                               flag_name(code) + " (" + std::to_string(code) + ")" +
                               (last_message.empty() ? "" : ": " + last_message));
  }

  // ---- the model as ARKODE sees it ----------------------------------------------------------

  // A State holding the values of y: the State itself when y wraps it (ARKODE's stage and
  // result vector), else the scratch State filled from ARKODE's own vector.
  const State& view(N_Vector v) {
    if (part(v, 0) == state->position.data()) return *state;
    const int n = state->size();
    scratch.position = Eigen::Map<const Eigen::Array2Xd>(part(v, 0), 2, n);
    scratch.velocity = Eigen::Map<const Eigen::Array2Xd>(part(v, 1), 2, n);
    scratch.omega = Eigen::Map<const Eigen::ArrayXd>(part(v, 2), n);
    if (!state->history.empty()) {
      const double* s = part(v, 3);
      scratch.history.assign(s, s + state->history.size());
    }
    return scratch;
  }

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

  void root_functions(N_Vector v, double* g) {
    model->event_functions(view(v), events);
    g[0] = events[0];
    g[1] = events[1];
  }

  static int rhs_fn(sunrealtype, N_Vector v, N_Vector dv, void* data) {
    auto* self = static_cast<Impl*>(data);
    try {
      self->rhs(v, dv);
      return 0;
    } catch (...) {
      self->callback_error = std::current_exception();
      return -1; // unrecoverable
    }
  }
  static int project_fn(sunrealtype, N_Vector v, void* data) {
    auto* self = static_cast<Impl*>(data);
    try {
      self->project(v);
      return 0;
    } catch (...) {
      self->callback_error = std::current_exception();
      return -1;
    }
  }
  static int root_fn(sunrealtype, N_Vector v, sunrealtype* g, void* data) {
    auto* self = static_cast<Impl*>(data);
    try {
      self->root_functions(v, g);
      return 0;
    } catch (...) {
      self->callback_error = std::current_exception();
      return -1;
    }
  }
  static void error_fn(int, const char*, const char* function, char* message, void* data) {
    static_cast<Impl*>(data)->last_message = std::string(function) + ": " + message;
  }

  // ---- integrator memory ----------------------------------------------------------------------

  void create() {
    mem.reset(ERKStepCreate(rhs_fn, state->time, y.get(), ctx.get()));
    if (!mem) throw std::runtime_error("ARKODE: ERKStepCreate failed");
    void* m = mem.get();
    check(ERKStepSetErrHandlerFn(m, error_fn, this), "ERKStepSetErrHandlerFn");
    check(ERKStepSetUserData(m, this), "ERKStepSetUserData");
    check(ERKStepSetTableNum(m, table->id), "ERKStepSetTableNum");
    check(ERKStepSetPostprocessStepFn(m, project_fn), "ERKStepSetPostprocessStepFn");
    // Cubic Hermite needs only f at both ends of a step, which ERK has anyway.
    check(ERKStepSetInterpolantDegree(m, 3), "ERKStepSetInterpolantDegree");
    check(ERKStepSetMaxNumSteps(m, 1000000), "ERKStepSetMaxNumSteps");
    if (options.adaptive) {
      check(ERKStepSStolerances(m, options.rtol, options.atol), "ERKStepSStolerances");
      check(ERKStepSetMaxStep(m, options.dt), "ERKStepSetMaxStep");
      check(ERKStepSetInitStep(m, options.dt), "ERKStepSetInitStep");
    } else {
      check(ERKStepSetFixedStep(m, options.dt), "ERKStepSetFixedStep");
    }
    if (roots) {
      enable_roots();
      set_root_directions();
    }
  }

  // A new layout of y (the history length changed): ARKODE re-clones its vectors from y and
  // keeps its counters.
  void resize() {
    check(ERKStepResize(mem.get(), y.get(), 1.0, state->time, nullptr, nullptr), "ERKStepResize");
    ++resets;
  }

  void reset(double t) {
    if (options.adaptive) { // start from the last step size, not ARKODE's estimate
      double h = 0;
      check(ERKStepGetCurrentStep(mem.get(), &h), "ERKStepGetCurrentStep");
      if (h > 0)
        check(ERKStepSetInitStep(mem.get(), std::min(h, options.dt)), "ERKStepSetInitStep");
    }
    check(ERKStepReset(mem.get(), t, y.get()), "ERKStepReset");
    ++resets;
    if (roots) set_root_directions();
  }

  // ---- root finding (two-disk scenes) ---------------------------------------------------------

  void enable_roots() {
    check(ERKStepRootInit(mem.get(), 2, root_fn), "ERKStepRootInit");
    check(ERKStepSetNoInactiveRootWarn(mem.get()), "ERKStepSetNoInactiveRootWarn");
  }

  // Only the crossing that can come next, from the signs of the event functions (after a
  // kick), or the reverse of the crossing just found (after a root: the restart sits a
  // rounding error from the root, on either side, and must not find it again).
  void set_root_directions(const std::array<int, 2>* found = nullptr) {
    model->event_functions(*state, events);
    std::array<int, 2> direction{events[0] < 0 ? 1 : -1, events[1] > 0 ? -1 : 1};
    if (found)
      for (int k = 0; k < 2; ++k)
        if ((*found)[k] != 0) direction[k] = -(*found)[k];
    check(ERKStepSetRootDirection(mem.get(), direction.data()), "ERKStepSetRootDirection");
  }

  static void pack(const State& s, std::vector<double>& out) {
    out.clear();
    out.insert(out.end(), s.position.data(), s.position.data() + s.position.size());
    out.insert(out.end(), s.velocity.data(), s.velocity.data() + s.velocity.size());
    out.insert(out.end(), s.omega.data(), s.omega.data() + s.omega.size());
    out.insert(out.end(), s.history.begin(), s.history.end());
  }
  // The State as step() returned it, unchanged? (Else ARKODE's own y_n is stale.)
  bool untouched(const State& s) const {
    const auto same = [](const double* a, const double* b, std::size_t n) {
      return std::equal(a, a + n, b);
    };
    std::size_t at = 0;
    const std::size_t n = s.position.size() + s.velocity.size() + s.omega.size() + s.history.size();
    if (returned.size() != n) return false;
    for (const auto& [data, size] : {std::pair{s.position.data(), std::size_t(s.position.size())},
                                     std::pair{s.velocity.data(), std::size_t(s.velocity.size())},
                                     std::pair{s.omega.data(), std::size_t(s.omega.size())},
                                     std::pair{s.history.data(), s.history.size()}}) {
      if (!same(data, returned.data() + at, size)) return false;
      at += size;
    }
    return true;
  }

  void save_prev(double t) {
    t_prev = t;
    pack(*state, y_prev);
  }
  void restore_prev() {
    State& s = *state;
    const double* p = y_prev.data();
    std::copy(p, p + s.position.size(), s.position.data());
    p += s.position.size();
    std::copy(p, p + s.velocity.size(), s.velocity.data());
    p += s.velocity.size();
    std::copy(p, p + s.omega.size(), s.omega.data());
    p += s.omega.size();
    std::copy(p, p + s.history.size(), s.history.begin());
  }

  static double tiny_time(double t, double dt) {
    return 64 * std::numeric_limits<double>::epsilon() * (std::abs(t) + dt);
  }

  // Integrates from the saved start of the step that found a root to t over the smooth side
  // only, root finding off (the root sits at the end). Leaves the State at t.
  void restep_to(double t) {
    restore_prev();
    check(ERKStepRootInit(mem.get(), 0, nullptr), "ERKStepRootInit");
    check(ERKStepReset(mem.get(), t_prev, y.get()), "ERKStepReset");
    ++resets;
    const double h = t - t_prev;
    if (h <= tiny_time(t, options.dt)) return;
    if (options.adaptive)
      check(ERKStepSetInitStep(mem.get(), h), "ERKStepSetInitStep");
    else
      check(ERKStepSetFixedStep(mem.get(), h), "ERKStepSetFixedStep");
    check(ERKStepSetStopTime(mem.get(), t), "ERKStepSetStopTime");
    double tret = 0;
    check(ERKStepEvolve(mem.get(), t, y.get(), &tret, ARK_NORMAL), "ERKStepEvolve");
    if (!options.adaptive) check(ERKStepSetFixedStep(mem.get(), options.dt), "ERKStepSetFixedStep");
  }

  // d(gap)/dt of the pair (0, 1).
  double gap_rate() const {
    const State& s = *state;
    double dx = s.position(0, 0) - s.position(0, 1), dy = s.position(1, 0) - s.position(1, 1);
    if (model->box().periodic) minimum_image<true>(model->box(), dx, dy);
    const double dvx = s.velocity(0, 0) - s.velocity(0, 1),
                 dvy = s.velocity(1, 0) - s.velocity(1, 1);
    return (dx * dvx + dy * dvy) / std::hypot(dx, dy);
  }

  // A root at t_root of the step that began at t_prev: redo that step up to the root (so no
  // step straddles the non-smooth point), then restart there. Onset needs care, since with
  // damping the force jumps there: Newton steps on the gap find t_in, where the disks overlap
  // by eta (a few rounding errors of the positions), and t_out, where they are eta apart; the
  // step is redone to t_out (every stage before the contact), bridged to t_in, and restarted
  // at t_in (every stage after). The bridge costs an impulse error of order eta / delta_max.
  double handle_root(double t_root) {
    std::array<int, 2> found{0, 0};
    check(ERKStepGetRootInfo(mem.get(), found.data()), "ERKStepGetRootInfo");
    ++root_returns;
    restep_to(t_root);
    const bool onset = found[0]<0, release = found[0]> 0;
    if (onset) {
      const double eta = 8 * std::numeric_limits<double>::epsilon() *
                         (state->position.abs().maxCoeff() + model->particles().radius.maxCoeff());
      double rate = gap_rate();
      for (int k = 0; k < 6 && rate < 0; ++k) {
        model->event_functions(*state, events);
        const double miss = events[0] + eta;
        if (std::abs(miss) <= 0.5 * eta) break;
        t_root = std::max(t_prev, t_root - miss / rate);
        restep_to(t_root);
        rate = gap_rate();
      }
      if (rate < 0) {
        const double t_in = t_root, t_out = std::max(t_prev, t_in + 2 * eta / rate);
        restep_to(t_out);
        save_prev(t_out);
        restep_to(t_in);
      }
      if (collisions == 0) { // the instant of zero gap, by a Newton step from t_in
        model->event_functions(*state, events);
        t_start = rate < 0 ? t_root - events[0] / rate : t_root;
      }
      ++collisions;
    } else if (release && std::isnan(t_end) && collisions == 1) {
      model->event_functions(*state, events);
      t_end = t_root - events[0] / gap_rate(); // Newton on the gap: reported time only
    }
    enable_roots();
    check(ERKStepReset(mem.get(), t_root, y.get()), "ERKStepReset");
    ++resets;
    set_root_directions(&found);
    return t_root;
  }

  // ---- one macro step -------------------------------------------------------------------------

  void integrate(double t0, double t1) {
    void* m = mem.get();
    double tret = t0;
    if (!roots) {
      check(ERKStepSetStopTime(m, t1), "ERKStepSetStopTime");
      check(ERKStepEvolve(m, t1, y.get(), &tret, ARK_NORMAL), "ERKStepEvolve");
      return;
    }
    double t = t0;
    while (t1 - t > tiny_time(t1, options.dt)) {
      save_prev(t);
      check(ERKStepSetStopTime(m, t1), "ERKStepSetStopTime");
      const int flag = ERKStepEvolve(m, t1, y.get(), &tret, ARK_ONE_STEP);
      check(flag, "ERKStepEvolve");
      if (flag == ARK_ROOT_RETURN)
        t = handle_root(tret);
      else if (flag == ARK_TSTOP_RETURN)
        return;
      else
        t = tret;
    }
  }

  // A kick changes v, so also F_n (normal damping) and the cap: the histories are projected
  // again, onto the cap after the kick.
  void kick(const Agitation& a, double fraction) {
    const Particles& p = model->particles();
    const double amplitude = fraction * std::sqrt(a.Gamma * options.dt);
    for (int i = 0; i < state->size(); ++i) {
      const auto r = a.unit_kick(state->step, i);
      state->velocity(0, i) += amplitude * p.inv_mass[i] * r[0];
      state->velocity(1, i) += amplitude * p.inv_mass[i] * r[1];
    }
    if (!state->history.empty()) {
      model->evaluate(*state, 0.0, projected);
      ++projections;
      std::copy(projected.history.begin(), projected.history.end(), state->history.begin());
    }
    needs_reset = true;
  }

  void step(State& s, Model& md) {
    state = &s;
    model = &md;
    const auto& agitation = md.agitation();
    gamma = agitation ? agitation->gamma : 0.0;

    md.refresh_pairs(s); // a no-op unless the State was set from outside; fixed over the step
    const long builds = md.neighbour_builds();
    // First step, or a State set or changed from outside (O(N) to check, cheaper than being
    // wrong: ARKODE would go on from its own copy of y).
    const bool replaced = s.step != primed_step || (!needs_reset && !untouched(s));
    bool dirty = needs_reset || replaced || builds != builds_seen;
    if (replaced || builds != builds_seen) {
      scratch.pairs = s.pairs;
      builds_seen = builds;
    }
    if (!mem) {
      // Root finding needs the model's event functions (the gap and, with damping, the clamp).
      md.event_functions(s, events);
      roots = s.size() == 2 && events.size() == 2;
      y.wrap(s, ctx.get());
      create();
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

    if (agitation && options.splitting == "strang") {
      kick(*agitation, 0.5);
      dirty = true;
    }
    if (dirty) reset(s.time);
    needs_reset = false;

    const double t0 = s.time, t1 = s.time + options.dt;
    integrate(t0, t1);

    if (agitation) kick(*agitation, options.splitting == "strang" ? 0.5 : 1.0);
    s.time = t1;
    ++s.step;
    primed_step = s.step;
    // Refreshed at the end too, like every stepper, so that a rebuilt list belongs to the
    // positions returned; a rebuild re-lays out s, which the next step sees (resize or reset).
    md.refresh_pairs(s);
    if (!needs_reset) pack(s, returned);
  }

  std::map<std::string, double> counters() const {
    std::map<std::string, double> out;
    long steps = 0, attempts = 0, rhs_evals = 0, failures = 0, expsteps = 0, accsteps = 0;
    if (mem) {
      ERKStepGetTimestepperStats(mem.get(), &expsteps, &accsteps, &attempts, &rhs_evals, &failures);
      ERKStepGetNumSteps(mem.get(), &steps);
    }
    out["integrator/steps"] = double(steps);
    out["integrator/step_attempts"] = double(attempts);
    out["integrator/rhs_evaluations"] = double(rhs_evals);
    out["integrator/error_test_failures"] = double(failures);
    out["integrator/projections"] = double(projections);
    out["integrator/resets"] = double(resets);
    out["integrator/root_returns"] = double(root_returns);
    if (collisions > 0) {
      out["collision/count"] = double(collisions);
      out["collision/t_start"] = t_start;
      if (!std::isnan(t_end)) out["collision/t_end"] = t_end;
    }
    return out;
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

} // namespace granudiff
