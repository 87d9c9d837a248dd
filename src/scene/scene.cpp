#include "src/scene/scene.hpp"

#include "integrators/stepper.hpp"
#include "src/core/errors.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

namespace granudiff {

namespace {

const std::vector<std::string> kKeys = {
    "system.n",
    "system.radii",
    "system.mass",
    "system.box",
    "system.periodic",
    "contact.kn",
    "contact.kt",
    "contact.mu",
    "contact.gamma_n",
    "agitation.gamma",
    "agitation.Gamma",
    "initial.position",
    "initial.placement",
    "initial.velocity",
    "initial.omega",
    "integrator.stepper",
    "integrator.dt",
    "neighbours.skin",
    "run.steps",
    "run.seed",
    "run.trajectory_every",
    "run.check_every",
    "agitation.noise",
    "integrator.splitting",
    "integrator.table",
    "integrator.adaptive",
    "integrator.rtol",
    "integrator.atol",
    "system.phi",
    "agitation.temperature",
    "agitation.calibration_tolerance",
    "agitation.calibration_block",
    "agitation.calibration_warmup",
    "agitation.calibration_max_steps",
    "agitation.Gamma_max",
    "initial.from",
    "prepare.phi_initial",
    "prepare.dphi",
    "prepare.dphi_coarse",
    "prepare.phi_fine",
    "prepare.force_tolerance",
    "prepare.fire_dt",
    "prepare.max_relax_steps",
    "jam.seeds",
    "jam.pressure_threshold",
    "jam.pressure_stop",
    "jam.phi_max",
    "run.checkpoint_every",
    "run.equilibrate",
    "agitation.Gamma_from",
};

// A value as the user wrote it, on one line: floats in their shortest round-trip form
// (0.3, not 0.29999999999999999), arrays in TOML style, long values cut.
std::string show_full(const toml::node& node) {
  if (auto v = node.value_exact<double>()) {
    char buffer[32];
    const auto end = std::to_chars(buffer, buffer + sizeof buffer, *v).ptr;
    return std::string(buffer, end);
  }
  if (auto v = node.value_exact<std::int64_t>()) return std::to_string(*v);
  if (auto v = node.value_exact<bool>()) return *v ? "true" : "false";
  if (auto v = node.value_exact<std::string>()) return "\"" + *v + "\"";
  if (const toml::array* a = node.as_array()) {
    std::string out = "[";
    for (std::size_t k = 0; k < a->size(); ++k)
      out += (k ? ", " : " ") + show_full((*a)[k]);
    return out + " ]";
  }
  return "{...}";
}

std::string show(const toml::node& node) {
  std::string s = show_full(node);
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

std::string section_of(const std::string& key) {
  return key.substr(0, key.find('.'));
}
std::string name_of(const std::string& key) {
  return key.substr(key.find('.') + 1);
}

// Typed access to "section.key" with defaults written back, so that `table` ends up holding
// every resolved key.
class Reader {
public:
  explicit Reader(toml::table& table) : table_(table) {}

  bool has(const std::string& key) const { return node(key) != nullptr; }
  bool has_section(const std::string& section) const { return table_.contains(section); }

  double number(const std::string& key, std::optional<double> fallback) {
    const toml::node* n = node(key);
    if (!n) return missing(key, fallback, "a number is required");
    if (auto v = n->value_exact<double>()) return *v;
    if (auto v = n->value_exact<std::int64_t>()) return static_cast<double>(*v);
    throw InputError(key, show(*n), "must be a number");
  }

  std::int64_t integer(const std::string& key, std::optional<std::int64_t> fallback) {
    const toml::node* n = node(key);
    if (!n) return missing(key, fallback, "an integer is required");
    if (auto v = n->value_exact<std::int64_t>()) return *v;
    throw InputError(key, show(*n), "must be an integer");
  }

  bool boolean(const std::string& key, bool fallback) {
    const toml::node* n = node(key);
    if (!n) return missing<bool>(key, fallback, "");
    if (auto v = n->value_exact<bool>()) return *v;
    throw InputError(key, show(*n), "must be true or false");
  }

  std::string string(const std::string& key, std::optional<std::string> fallback) {
    const toml::node* n = node(key);
    if (!n) return missing(key, fallback, "a string is required");
    if (auto v = n->value_exact<std::string>()) return *v;
    throw InputError(key, show(*n), "must be a string");
  }

  // A flat array of `count` numbers.
  std::vector<double> numbers(const std::string& key, std::size_t count,
                              std::optional<std::vector<double>> fallback) {
    const toml::node* n = node(key);
    const std::string what = "must be an array of " + std::to_string(count) + " numbers";
    if (!n) {
      if (!fallback) throw InputError(key, "(missing)", what);
      toml::array a;
      for (double x : *fallback)
        a.push_back(x);
      set(key, std::move(a));
      return *fallback;
    }
    const toml::array* a = n->as_array();
    if (!a || a->size() != count) throw InputError(key, show(*n), what);
    std::vector<double> out;
    for (const toml::node& e : *a) {
      if (auto v = e.value<double>())
        out.push_back(*v);
      else
        throw InputError(key, show(*n), what);
    }
    return out;
  }

  // An array of `count` pairs [x, y], or zeros when missing and `zero_default`.
  Eigen::Array2Xd points(const std::string& key, int count, bool zero_default) {
    const toml::node* n = node(key);
    const std::string what = "must be an array of " + std::to_string(count) + " pairs [x, y]";
    if (!n) {
      if (!zero_default) throw InputError(key, "(missing)", what);
      set(key, std::string("zeros")); // recorded as such: n pairs of zeros would bloat the record
      return Eigen::Array2Xd::Zero(2, count);
    }
    const toml::array* a = n->as_array();
    if (!a || static_cast<int>(a->size()) != count) throw InputError(key, show(*n), what);
    Eigen::Array2Xd out(2, count);
    for (int i = 0; i < count; ++i) {
      const toml::array* p = (*a)[i].as_array();
      std::optional<double> x, y;
      if (p && p->size() == 2) x = (*p)[0].value<double>(), y = (*p)[1].value<double>();
      if (!x || !y) throw InputError(key + "[" + std::to_string(i) + "]", show((*a)[i]), what);
      out(0, i) = *x;
      out(1, i) = *y;
    }
    return out;
  }

  Eigen::ArrayXd scalars(const std::string& key, int count) {
    const toml::node* n = node(key);
    if (!n) {
      set(key, std::string("zeros"));
      return Eigen::ArrayXd::Zero(count);
    }
    const std::string what = "must be an array of " + std::to_string(count) + " numbers";
    const toml::array* a = n->as_array();
    if (!a || static_cast<int>(a->size()) != count) throw InputError(key, show(*n), what);
    Eigen::ArrayXd out(count);
    for (int i = 0; i < count; ++i) {
      auto v = (*a)[i].value<double>();
      if (!v) throw InputError(key, show(*n), what);
      out[i] = *v;
    }
    return out;
  }

  // The value of a present key as the user wrote it.
  std::string shown(const std::string& key) const { return show(*node(key)); }

  // Records a derived default (e.g. the default box) so that it appears in Scene::resolved.
  void record(const std::string& key, const std::vector<double>& values) {
    toml::array a;
    for (double x : values)
      a.push_back(x);
    set(key, std::move(a));
  }

private:
  const toml::node* node(const std::string& key) const {
    const toml::table* s = table_[section_of(key)].as_table();
    return s ? s->get(name_of(key)) : nullptr;
  }
  template <class T> void set(const std::string& key, T&& value) {
    auto [it, inserted] = table_.insert(section_of(key), toml::table{});
    it->second.as_table()->insert_or_assign(name_of(key), std::forward<T>(value));
  }
  template <class T>
  T missing(const std::string& key, const std::optional<T>& fallback, const std::string& what) {
    if (!fallback) throw InputError(key, "(missing)", what);
    set(key, *fallback);
    return *fallback;
  }
  toml::table& table_;
};

void reject_unknown_keys(const toml::table& table) {
  for (auto&& [section, node] : table) {
    const std::string s(section.str());
    const toml::table* t = node.as_table();
    if (!t) throw InputError(s, show(node), "unknown top-level key; a scene has only sections");
    bool known_section = false;
    for (const auto& k : kKeys)
      known_section |= section_of(k) == s;
    if (!known_section)
      throw InputError("[" + s + "]", "(section)",
                       "unknown section; allowed: system, contact, agitation, initial, "
                       "integrator, neighbours, run, prepare, jam");
    for (auto&& [name, value] : *t) {
      const std::string key = s + "." + std::string(name.str());
      if (std::find(kKeys.begin(), kKeys.end(), key) == kKeys.end()) {
        std::string allowed;
        for (const auto& k : kKeys)
          if (section_of(k) == s) allowed += (allowed.empty() ? "" : ", ") + name_of(k);
        throw InputError(key, show(value), "unknown key; allowed in [" + s + "]: " + allowed);
      }
    }
  }
}

void apply_override(toml::table& table, const std::string& assignment) {
  const auto eq = assignment.find('=');
  const std::string key = assignment.substr(0, eq);
  const auto dot = key.find('.');
  if (eq == std::string::npos || dot == std::string::npos || dot == 0 || dot + 1 == key.size() ||
      key.find('.', dot + 1) != std::string::npos)
    throw InputError("--set", assignment, "must be section.key=VALUE");
  const std::string text = assignment.substr(eq + 1);
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + text);
  } catch (const toml::parse_error&) {
    parsed = toml::table{{"v", text}}; // a bare word: take it as a string
  }
  auto [it, inserted] = table.insert(section_of(key), toml::table{});
  toml::table* section = it->second.as_table();
  if (!section) throw InputError(section_of(key), "(not a section)", "must be a [section]");
  section->insert_or_assign(name_of(key), std::move(*parsed.get("v")));
}

void require(bool ok, const std::string& key, double value, const std::string& allowed) {
  if (ok) return;
  std::ostringstream v;
  v.precision(10);
  v << value;
  throw InputError(key, v.str(), allowed);
}

std::string show_number(double value) {
  std::ostringstream v;
  v.precision(10);
  v << value;
  return v.str();
}

void read_prepare(Reader& in, PrepareParams& p) {
  p.phi_initial = in.number("prepare.phi_initial", 0.4);
  require(p.phi_initial > 0 && p.phi_initial <= 0.55, "prepare.phi_initial", p.phi_initial,
          "must be > 0 and at most 0.55 (random sequential placement of disks stalls near 0.55)");
  p.dphi = in.number("prepare.dphi", 1e-3);
  require(p.dphi > 0 && p.dphi <= 0.05, "prepare.dphi", p.dphi, "must be > 0 and at most 0.05");
  p.dphi_coarse = in.number("prepare.dphi_coarse", 0.01);
  require(p.dphi_coarse >= p.dphi && p.dphi_coarse <= 0.05, "prepare.dphi_coarse", p.dphi_coarse,
          "must be at least prepare.dphi = " + show_number(p.dphi) + " and at most 0.05");
  p.phi_fine = in.number("prepare.phi_fine", 0.7);
  require(p.phi_fine > 0 && p.phi_fine < kClosePacking, "prepare.phi_fine", p.phi_fine,
          "must be > 0 and below 0.9069");
  p.force_tolerance = in.number("prepare.force_tolerance", 1e-4);
  require(p.force_tolerance > 0 && std::isfinite(p.force_tolerance), "prepare.force_tolerance",
          p.force_tolerance, "must be > 0");
  p.fire_dt = in.number("prepare.fire_dt", 3e-4);
  require(p.fire_dt > 0 && std::isfinite(p.fire_dt), "prepare.fire_dt", p.fire_dt, "must be > 0");
  p.max_relax_steps = in.integer("prepare.max_relax_steps", std::int64_t{200'000});
  require(p.max_relax_steps >= 1, "prepare.max_relax_steps", double(p.max_relax_steps),
          "must be >= 1");
}

void read_jam(Reader& in, JamParams& j) {
  j.seeds = in.integer("jam.seeds", std::int64_t{5});
  require(j.seeds >= 1 && j.seeds <= 10000, "jam.seeds", double(j.seeds),
          "must be an integer from 1 to 10000");
  j.pressure_threshold = in.number("jam.pressure_threshold", 1e-6);
  require(j.pressure_threshold > 0 && std::isfinite(j.pressure_threshold), "jam.pressure_threshold",
          j.pressure_threshold, "must be > 0 (pressure in units of Kn)");
  j.pressure_stop = in.number("jam.pressure_stop", 1e-4);
  require(j.pressure_stop > j.pressure_threshold && std::isfinite(j.pressure_stop),
          "jam.pressure_stop", j.pressure_stop,
          "must exceed jam.pressure_threshold = " + show_number(j.pressure_threshold));
  j.phi_max = in.number("jam.phi_max", 0.9);
  require(j.phi_max > 0 && j.phi_max < kClosePacking, "jam.phi_max", j.phi_max,
          "must be > 0 and below the close-packing fraction 0.9069 of disks");
}

void read_agitation(Reader& in, Scene& s) {
  AgitationParams a;
  a.gamma = in.number("agitation.gamma", 1.0);
  require(a.gamma > 0 && std::isfinite(a.gamma), "agitation.gamma", a.gamma, "must be > 0");
  const bool by_temperature = in.has("agitation.temperature");
  if (by_temperature && in.has("agitation.Gamma"))
    throw InputError("agitation.temperature", in.shown("agitation.temperature"),
                     "give exactly one of agitation.Gamma and agitation.temperature, not both");
  if (!by_temperature) {
    for (const char* key :
         {"agitation.calibration_tolerance", "agitation.calibration_block",
          "agitation.calibration_warmup", "agitation.calibration_max_steps", "agitation.Gamma_max"})
      if (in.has(key))
        throw InputError(key, in.shown(key),
                         "only with agitation.temperature (a calibrated Gamma)");
    if (!in.has("agitation.Gamma"))
      throw InputError("agitation.Gamma", "(missing)",
                       "a number is required (or agitation.temperature, to calibrate Gamma)");
    a.Gamma = in.number("agitation.Gamma", std::nullopt);
    require(a.Gamma >= 0 && std::isfinite(a.Gamma), "agitation.Gamma", a.Gamma, "must be >= 0");
  } else {
    CalibrationParams c;
    c.temperature = in.number("agitation.temperature", std::nullopt);
    require(c.temperature > 0 && std::isfinite(c.temperature), "agitation.temperature",
            c.temperature, "must be > 0");
    // The free-disk value T = Gamma / (4 m gamma) is the first guess (models/agitation.hpp).
    a.Gamma = 4 * s.mass * a.gamma * c.temperature;
    c.tolerance = in.number("agitation.calibration_tolerance", 0.01);
    require(c.tolerance > 0 && c.tolerance < 0.5, "agitation.calibration_tolerance", c.tolerance,
            "must be > 0 and below 0.5 (relative)");
    c.block = in.integer("agitation.calibration_block", std::int64_t{2000});
    require(c.block >= 1, "agitation.calibration_block", double(c.block), "must be >= 1 steps");
    c.warmup = in.integer("agitation.calibration_warmup", std::int64_t{200'000});
    require(c.warmup >= 0, "agitation.calibration_warmup", double(c.warmup), "must be >= 0 steps");
    c.max_steps = in.integer("agitation.calibration_max_steps", std::int64_t{2'000'000});
    require(c.max_steps >= c.block, "agitation.calibration_max_steps", double(c.max_steps),
            "must be at least agitation.calibration_block = " + std::to_string(c.block));
    c.Gamma_max = in.number("agitation.Gamma_max", 100 * a.Gamma);
    require(c.Gamma_max > 0 && std::isfinite(c.Gamma_max), "agitation.Gamma_max", c.Gamma_max,
            "must be > 0");
    a.calibration = c;
  }
  a.noise = in.string("agitation.noise", std::string("uniform"));
  if (a.noise != "uniform" && a.noise != "gaussian")
    throw InputError("agitation.noise", "\"" + a.noise + "\"",
                     "must be \"uniform\" or \"gaussian\"");
  s.agitation = a;
}

Scene read_scene(toml::table table, ScenePurpose purpose) {
  reject_unknown_keys(table);
  Reader in(table);
  Scene s;
  const bool run = purpose == ScenePurpose::run;

  const std::int64_t n = in.integer("system.n", std::nullopt);
  require(n >= 2 && n <= 100'000'000, "system.n", double(n), "must be an integer >= 2");
  s.n = static_cast<int>(n);
  const auto radii = in.numbers("system.radii", 2, std::vector<double>{0.5, 0.7});
  s.r_small = radii[0];
  s.r_large = radii[1];
  require(s.r_small > 0 && std::isfinite(s.r_small), "system.radii[0]", s.r_small, "must be > 0");
  require(s.r_large > 0 && std::isfinite(s.r_large), "system.radii[1]", s.r_large, "must be > 0");
  s.mass = in.number("system.mass", 1.0);
  require(s.mass > 0 && std::isfinite(s.mass), "system.mass", s.mass, "must be > 0");
  s.periodic = in.boolean("system.periodic", true);
  if (in.has("system.phi")) {
    s.phi = in.number("system.phi", std::nullopt);
    require(*s.phi > 0 && *s.phi < kClosePacking, "system.phi", *s.phi,
            "must be > 0 and below the close-packing fraction 0.9069 of disks");
  }
  if (purpose == ScenePurpose::prepare && !s.phi)
    throw InputError("system.phi", "(missing)",
                     "a number is required: the area fraction that prepare compresses to");
  if (!run && !s.periodic)
    throw InputError("system.periodic", "false",
                     "prepare and jam compress a periodic box: must be true");

  // [prepare] and [jam] are read for the commands that use them, and validated wherever given.
  if (!run || in.has_section("prepare")) read_prepare(in, s.prepare);
  if (purpose == ScenePurpose::jam || in.has_section("jam")) read_jam(in, s.jam);

  s.kn = in.number("contact.kn", 2e5);
  require(s.kn > 0 && std::isfinite(s.kn), "contact.kn", s.kn, "must be > 0");
  s.kt = in.number("contact.kt", 2e5);
  require(s.kt >= 0 && std::isfinite(s.kt), "contact.kt", s.kt, "must be >= 0");
  s.mu = in.number("contact.mu", 0.1);
  require(s.mu >= 0 && std::isfinite(s.mu), "contact.mu", s.mu, "must be >= 0");
  s.gamma_n = in.number("contact.gamma_n", 5.0);
  require(s.gamma_n >= 0 && std::isfinite(s.gamma_n), "contact.gamma_n", s.gamma_n, "must be >= 0");

  if (in.has_section("agitation")) read_agitation(in, s);

  // Where the disks start: a packing file (box and positions from it), explicit positions, or
  // random placement; the box is system.box or, for prepare and jam, the seed-shaped box.
  if (in.has("initial.from")) {
    s.from = in.string("initial.from", std::nullopt);
    if (!run)
      throw InputError("initial.from", "\"" + s.from + "\"",
                       "is for run: prepare and jam place the disks themselves");
    if (in.has("initial.position") || in.has("initial.placement"))
      throw InputError("initial.from", "\"" + s.from + "\"",
                       "excludes initial.position and initial.placement (the positions come "
                       "from the packing)");
    if (in.has("system.box"))
      throw InputError("system.box", in.shown("system.box"),
                       "must not be given with initial.from: the box comes from the packing");
  } else {
    if (run && s.phi)
      throw InputError("initial.from", "(missing)",
                       "a run at system.phi = " + show_number(*s.phi) +
                           " starts from a packing: set initial.from to the file that "
                           "granudiff prepare writes");
    if (in.has("system.box") || run) {
      if (!in.has("system.box"))
        throw InputError("system.box", "(missing)",
                         "must be an array of 2 numbers [Lx, Ly] (or set initial.from to a "
                         "packing made by granudiff prepare)");
      const auto box = in.numbers("system.box", 2, std::nullopt);
      s.lx = box[0];
      s.ly = box[1];
      require(s.lx > 0 && std::isfinite(s.lx), "system.box[0]", s.lx, "must be > 0");
      require(s.ly > 0 && std::isfinite(s.ly), "system.box[1]", s.ly, "must be > 0");
    } else {
      std::tie(s.lx, s.ly) = seed_box(s.disk_area(), s.prepare.phi_initial);
      in.record("system.box", {s.lx, s.ly});
    }
    if (!run && !in.has("initial.position") && !in.has("initial.placement"))
      in.string("initial.placement", std::string("random")); // the seed's protocol
    if (!in.has("initial.position") && !in.has("initial.placement"))
      throw InputError("initial.position", "(missing)",
                       "give n pairs [x, y], set initial.placement = \"random\", or set "
                       "initial.from to a packing");
    s.placement = in.has("initial.position") ? "" : in.string("initial.placement", std::nullopt);
    if (!s.placement.empty() && s.placement != "random")
      throw InputError("initial.placement", "\"" + s.placement + "\"", "must be \"random\"");
    if (s.placement.empty()) {
      s.position = in.points("initial.position", s.n, false);
      for (int i = 0; i < s.n; ++i) {
        const double x = s.position(0, i), y = s.position(1, i);
        if (!(x >= 0 && x < s.lx && y >= 0 && y < s.ly))
          throw InputError("initial.position[" + std::to_string(i) + "]",
                           "[" + std::to_string(x) + ", " + std::to_string(y) + "]",
                           "must lie in the box [0, " + std::to_string(s.lx) + ") x [0, " +
                               std::to_string(s.ly) + ")");
      }
    }
  }
  s.velocity = in.points("initial.velocity", s.n, true);
  s.omega = in.scalars("initial.omega", s.n);
  if (!s.velocity.allFinite())
    throw InputError("initial.velocity", "(non-finite)", "must be finite");
  if (!s.omega.allFinite()) throw InputError("initial.omega", "(non-finite)", "must be finite");

  StepperOptions& o = s.integrator;
  o.name = in.string("integrator.stepper", std::string("verlet"));
  o.dt = in.number("integrator.dt", 5e-4);
  require(o.dt > 0 && std::isfinite(o.dt), "integrator.dt", o.dt, "must be > 0");
  o.splitting = in.string("integrator.splitting", std::string("lie"));
  o.table = in.string("integrator.table", std::string("dormand-prince"));
  o.adaptive = in.boolean("integrator.adaptive", false);
  o.rtol = in.number("integrator.rtol", 1e-8);
  require(o.rtol > 0 && std::isfinite(o.rtol), "integrator.rtol", o.rtol, "must be > 0");
  o.atol = in.number("integrator.atol", 1e-10);
  require(o.atol > 0 && std::isfinite(o.atol), "integrator.atol", o.atol, "must be > 0");
  validate_stepper_options(o); // names of steppers, tables and splittings
  s.skin = in.number("neighbours.skin", 0.3);
  require(s.skin > 0 && std::isfinite(s.skin), "neighbours.skin", s.skin, "must be > 0");

  s.steps = run ? in.integer("run.steps", std::nullopt) : in.integer("run.steps", 0);
  require(s.steps >= 0, "run.steps", double(s.steps), "must be >= 0");
  // A seed is never chosen silently: required whenever the run draws random numbers; a run that
  // draws none records seed 0 (unused).
  const bool needs_seed = s.agitation.has_value() || s.placement == "random";
  if (needs_seed && !in.has("run.seed"))
    throw InputError(
        "run.seed", "(missing)",
        "an integer >= 0 is required with [agitation] or initial.placement = \"random\"");
  const std::int64_t seed = in.integer("run.seed", std::int64_t{0});
  require(seed >= 0, "run.seed", double(seed), "must be an integer >= 0");
  s.seed = static_cast<std::uint64_t>(seed);
  s.has_seed = needs_seed || seed != 0;
  s.trajectory_every = in.integer("run.trajectory_every", 0);
  require(s.trajectory_every >= 0, "run.trajectory_every", double(s.trajectory_every),
          "must be >= 0 (0: no trajectory)");
  s.checkpoint_every = in.integer("run.checkpoint_every", 0);
  require(s.checkpoint_every >= 0, "run.checkpoint_every", double(s.checkpoint_every),
          "must be >= 0 (0: no checkpoints)");
  s.equilibrate = in.integer("run.equilibrate", 0);
  require(s.equilibrate >= 0, "run.equilibrate", double(s.equilibrate), "must be >= 0");
  s.check_every = in.integer("run.check_every", 100);
  require(s.check_every >= 1, "run.check_every", double(s.check_every), "must be >= 1");
  if (s.agitation && s.agitation->calibration && s.agitation->calibration->block < s.check_every)
    throw InputError("agitation.calibration_block", std::to_string(s.agitation->calibration->block),
                     "must be at least run.check_every = " + std::to_string(s.check_every) +
                         " (temperature is sampled at the checks)");

  if (s.from.empty()) {
    validate_box(s);
    if (purpose == ScenePurpose::prepare) {
      const double phi_box = s.disk_area() / (s.lx * s.ly);
      if (*s.phi < phi_box * (1 - 1e-12))
        throw InputError("system.phi", show_number(*s.phi),
                         "must be at least the area fraction " + show_number(phi_box) +
                             " of the initial box (prepare.phi_initial or system.box): prepare "
                             "only compresses");
    }
    if (purpose == ScenePurpose::jam) {
      const double phi_box = s.disk_area() / (s.lx * s.ly);
      if (s.jam.phi_max <= phi_box)
        throw InputError("jam.phi_max", show_number(s.jam.phi_max),
                         "must exceed the area fraction " + show_number(phi_box) +
                             " of the initial box (prepare.phi_initial or system.box)");
    }
  }
  s.resolved = std::move(table);
  return s;
}

} // namespace

const std::vector<std::string>& scene_keys() {
  return kKeys;
}

double Scene::disk_area() const {
  return M_PI * (n / 2 * r_small * r_small + (n - n / 2) * r_large * r_large);
}

std::pair<double, double> seed_box(double disk_area, double phi) {
  const double area = disk_area / phi;
  const double lx = std::sqrt(area * 57.0 / 102.0);
  return {lx, area / lx};
}

void validate_box(const Scene& s) {
  if (s.disk_area() >= kClosePacking * s.lx * s.ly)
    throw InputError("system.box", "[" + std::to_string(s.lx) + ", " + std::to_string(s.ly) + "]",
                     "too small: the disks would cover more than the close-packing fraction "
                     "0.9069 of it");
  if (s.periodic) {
    // The minimum image must be unique for every listed pair: a side must exceed twice the
    // largest listing range (two-disk scenes list their pair without a skin).
    const double r_max = std::max(s.r_small, s.r_large);
    const bool two = s.n == 2;
    const double need = 2 * (2 * r_max + (two ? 0.0 : s.skin));
    if (std::min(s.lx, s.ly) <= need)
      throw InputError("system.box", "[" + std::to_string(s.lx) + ", " + std::to_string(s.ly) + "]",
                       std::string("too small: a periodic side must exceed ") +
                           (two ? "2 (2 R_max)" : "2 (2 R_max + neighbours.skin)") + " = " +
                           std::to_string(need));
  }
}

Scene parse_scene(std::string_view toml_text, const std::vector<std::string>& overrides,
                  const std::string& origin, ScenePurpose purpose) {
  toml::table table;
  try {
    table = toml::parse(toml_text, origin);
  } catch (const toml::parse_error& e) {
    std::ostringstream where;
    where << e.source().begin;
    throw InputError(origin + ": TOML syntax error at " + where.str() + ": " +
                     std::string(e.description()));
  }
  for (const auto& o : overrides)
    apply_override(table, o);
  return read_scene(std::move(table), purpose);
}

Scene load_scene(const std::string& path, const std::vector<std::string>& overrides,
                 ScenePurpose purpose) {
  std::ifstream file(path);
  if (!file) throw InputError("scene", path, "cannot be read (no such file or no permission)");
  std::stringstream text;
  text << file.rdbuf();
  return parse_scene(text.str(), overrides, path, purpose);
}

} // namespace granudiff
