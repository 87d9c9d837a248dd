#include "src/io/file_schema.hpp"

#include "src/io/hdf5_file.hpp"

#include <stdexcept>

namespace granudiff {

namespace {

using namespace schema_units;

constexpr const char* kUnitSystem =
    "the scene's units (length = small-disk diameter, mass = disk mass m, time = the unit of "
    "integrator.dt, in which Kn, gamma_n, gamma and Gamma are given); schema_version, threads: "
    "count; granudiff_version, git_revision, library_versions, build_target, kind, threads_reason: "
    "text";

constexpr const char* kPackingAttributes =
    "n: count; box: length; phi: 1; pressure: mass/time^2 (contact virial); contact_number: 1; "
    "energy: mass length^2/time^2 (elastic, per disk); force_residual: mass length/time^2; "
    "max_overlap: length; seed: 1; compression_steps: steps; relaxation_steps: count (FIRE); "
    "preparation_key: text";

std::vector<FileSchemaEntries::Describe>& registered() {
  static std::vector<FileSchemaEntries::Describe> all;
  return all;
}

std::vector<ObjectSchema> build_table() {
  std::vector<ObjectSchema> t;
  const FileSchemaEntries::Add add = [&](std::string path, std::string units,
                                         std::string description) {
    t.push_back({std::move(path), std::move(units), std::move(description)});
  };

  // Every file.
  add("/", kUnitSystem,
      "a granudiff output file; attribute kind: run, packing or jam (README \"Output\")");
  add("/parameters", "each attribute in the units of its scene key (README \"Scene keys\")",
      "every resolved scene key as an attribute section.key (defaults included); arrays of more "
      "than 64 numbers as datasets");
  add("/parameters/initial.position", "length", "scene key initial.position: [N, 2] positions");
  add("/parameters/initial.velocity", "length/time",
      "scene key initial.velocity: [N, 2] velocities");
  add("/parameters/initial.omega", "1/time", "scene key initial.omega: [N] spins");

  // Run file: the observers' groups are described in their own files (FileSchemaEntries),
  // appended below.
  // Run file: the run layer's groups.
  add("/final",
      "n: count; box: length; phi: 1; energy: mass length^2/time^2 (elastic, per disk); seed: 1; "
      "time: time; step: steps",
      "the final state, with its own attributes (the box of the run; time and step end "
      "production); a later run can start from it (initial.from)");
  add("/final/position", "length", "[N, 2] positions, unwrapped");
  add("/final/velocity", "length/time", "[N, 2] velocities");
  add("/final/omega", "1/time", "[N] spins, counter-clockwise positive");
  add("/final/radius", "length", "[N] radii");
  add("/final/pairs", "index", "[P, 2] the touching pairs (i < j), sorted");
  add("/final/history", "length", "[P] tangential contact histories s (zeros without friction)");
  add("/summary",
      "temperature, temperature_error: mass length^2/time^2; pressure, pressure_error, "
      "pressure_contact: mass/time^2; pressure_over_kn: length^(1/2) (hertz; 1 with hooke); "
      "contact_number: 1; "
      "neighbour_builds, force_evaluations: count",
      "production averages over its second half, with block-average errors, and the run's "
      "counters: force_evaluations, every force evaluation of the run, is its cost");
  add("/run",
      std::string("Gamma: ") + kKick +
          "; Gamma_source: text; first_step: steps; prepared_in_process: 0 or 1",
      "what the run decided: production Gamma and its source (\"calibrated\": the calibrated, "
      "frozen Gamma), production's first absolute step (its last is /final step)");
  add("/timing",
      "wall_seconds, prepare_seconds, calibration_seconds, equilibration_seconds, "
      "production_seconds: s (wall clock); particle_steps_per_second: 1/s (wall clock)",
      "wall-clock figures only (they differ between identical runs)");
  add("/integrator",
      "steps, step_attempts, rhs_evaluations, error_test_failures, projections, resets, "
      "root_returns: count",
      "the ARKODE stepper's own counters: steps, step_attempts, rhs_evaluations, "
      "error_test_failures are ERKStep's statistics (ERKStepGetTimestepperStats), projections, "
      "resets, root_returns the adapter's; rhs_evaluations is ARKODE's statistic, not the run's "
      "cost (/summary force_evaluations: every right-hand-side call and projection)");
  add("/calibration",
      std::string("temperature_target, equilibration_temperature, "
                  "equilibration_temperature_error: ") +
          kEnergy + "; Gamma_initial: " + kKick +
          "; temperature_within_tolerance: 0 or 1; equilibration_steps: steps; "
          "equilibration_time: time; rounds: count",
      "the calibration of Gamma to agitation.temperature: the Gamma it froze is /run Gamma, the "
      "production T it gave /summary temperature");
  add("/resumes", "meaning: text", "resumes that changed integrator.dt");
  add("/resumes/step", "steps", "absolute step from which dt_after applies");
  add("/resumes/dt_before", "time", "integrator.dt before the resume");
  add("/resumes/dt_after", "time", "integrator.dt after the resume");

  // A packing: /packing of a packing file, /preparation of a run that prepared in-process.
  for (const std::string g : {"/packing", "/preparation"}) {
    add(g, kPackingAttributes,
        g == "/packing"
            ? "the packing at rest after compression to system.phi"
            : "the packing this run prepared in-process, as /packing of a packing file");
    add(g + "/position", "length", "[N, 2] positions, folded into [0, Lx) x [0, Ly)");
    add(g + "/radius", "length", "[N] radii");
    add(g + "/pairs", "index", "[P, 2] the touching pairs (i < j), sorted");
    add(g + "/history", "length", "[P] tangential contact histories s (zeros without friction)");
  }
  // A packing tiled from a moving state (a run file) keeps its velocities and spins.
  add("/packing/velocity", "length/time", "[N, 2] velocities (a packing tiled from a run file)");
  add("/packing/omega", "1/time", "[N] spins, counter-clockwise positive (tiled from a run file)");
  add("/tiling", "source, source_preparation_key: text; copies, source_n: count",
      "provenance of a tiled packing (granudiff tile); /parameters and /compression are the "
      "source's");

  // Compression logs (packing file, in-process preparation) and jam curves: one entry per
  // compression step.
  const auto log = [&](const std::string& g, const char* pressure_units,
                       const char* pressure_text) {
    add(g + "/phi", "1", "area fraction after each compression step");
    add(g + "/pressure", pressure_units, pressure_text);
    add(g + "/contact_number", "1", "contacts per disk after each relaxation");
    add(g + "/energy", kEnergy, "elastic energy per disk after each relaxation");
    add(g + "/residual", kForce, "largest net force (and torque / R) after each relaxation");
    add(g + "/relaxation_steps", "count", "FIRE iterations of each relaxation");
  };
  for (const std::string g : {"/compression", "/preparation/compression"}) {
    add(g, kGroup, "the compression log, one entry per compression step");
    log(g, kPressure, "contact virial pressure after each relaxation");
  }
  add("/jam",
      std::string("phi_J, phi_J_std, phi_J_error, dphi: 1; seeds: count; pressure_threshold, "
                  "pressure_stop: ") +
          kReducedPressure + " (P / Kn); wall_seconds: s (wall clock)",
      "the jamming point: phi_J mean, spread and standard error over the seeds, and every "
      "compression curve");
  add("/jam/phi_J", "1", "[k] phi_J of each packing");
  add("/jam/z_J", "1", "[k] contact number at phi_J of each packing");
  add("/jam/seed", "1", "[k] run.seed of each packing");
  add("/jam/seed_<s>", kGroup, "the compression curve of the packing of seed s");
  log("/jam/seed_<s>", kReducedPressure, "P / Kn (contact virial) after each relaxation");

  // The observers' groups, in the order their files were linked.
  for (FileSchemaEntries::Describe describe : registered())
    describe(add);
  return t;
}

bool has_placeholder(std::string_view s) {
  return s.find('<') != std::string_view::npos;
}

// One component against one pattern component (at most one placeholder in it).
bool component_matches(std::string_view pattern, std::string_view name) {
  const std::size_t open = pattern.find('<');
  if (open == std::string_view::npos) return pattern == name;
  const std::size_t close = pattern.find('>', open);
  if (close == std::string_view::npos) throw std::logic_error("file schema: unclosed placeholder");
  const std::string_view head = pattern.substr(0, open), tail = pattern.substr(close + 1);
  return name.size() > head.size() + tail.size() && name.substr(0, head.size()) == head &&
         name.substr(name.size() - tail.size()) == tail;
}

std::vector<std::string_view> components(std::string_view path) {
  std::vector<std::string_view> out;
  std::size_t start = 1; // after the leading '/'
  while (start <= path.size()) {
    const std::size_t end = std::min(path.find('/', start), path.size());
    if (end > start) out.push_back(path.substr(start, end - start));
    start = end + 1;
  }
  return out;
}

void describe(hid_t object, const std::string& path, std::vector<std::string>& undescribed) {
  const ObjectSchema* s = find_schema(path);
  if (!s) undescribed.push_back(path);
  h5::write_attribute(object, "units", s ? s->units : std::string());
  h5::write_attribute(object, "description",
                      s ? s->description
                        : std::string("UNDESCRIBED: no entry in src/io/file_schema.cpp"));
}

// Describes every member of `group` (at `path`), depth first.
void describe_members(hid_t group, const std::string& path, std::vector<std::string>& undescribed) {
  for (const std::string& name : h5::members(group)) {
    const std::string member = (path == "/" ? "/" : path + "/") + name;
    h5::Handle object(H5Oopen(group, name.c_str(), H5P_DEFAULT), H5Oclose, "H5Oopen");
    describe(object.get(), member, undescribed);
    if (H5Iget_type(object.get()) == H5I_GROUP) describe_members(object.get(), member, undescribed);
  }
}

} // namespace

FileSchemaEntries::FileSchemaEntries(Describe describe) {
  registered().push_back(describe);
}

const std::vector<ObjectSchema>& file_schema() {
  static const std::vector<ObjectSchema> table = build_table();
  return table;
}

bool schema_matches(std::string_view pattern, std::string_view path) {
  const auto p = components(pattern), q = components(path);
  if (p.size() != q.size() || pattern.empty() || path.empty() || pattern[0] != '/' ||
      path[0] != '/')
    return false;
  for (std::size_t k = 0; k < p.size(); ++k)
    if (!component_matches(p[k], q[k])) return false;
  return true;
}

const ObjectSchema* find_schema(std::string_view path) {
  const ObjectSchema* pattern = nullptr;
  for (const ObjectSchema& s : file_schema()) {
    if (!has_placeholder(s.path)) {
      if (s.path == path) return &s;
    } else if (!pattern && schema_matches(s.path, path)) {
      pattern = &s;
    }
  }
  return pattern;
}

std::vector<std::string> describe_objects(hid_t file) {
  std::vector<std::string> undescribed;
  h5::Handle root = h5::open_group(file, "/");
  describe(root.get(), "/", undescribed);
  describe_members(root.get(), "/", undescribed);
  return undescribed;
}

} // namespace granudiff
