// Self-describing output files (src/io/file_schema.hpp): every group and dataset of a run file of
// each scene in studies/scenes (shortened, every observer on; calibration and an in-process
// preparation in agitated.toml, ARKODE's counters and located collisions in two-disk.toml), of a
// resumed run with a dt change, of a packing file, a tiled packing and a jam file carries
// non-empty `units` and `description` attributes, and they are the table's entry for its path.
// Reference: the table itself, which README "Output" names as the reference; no tolerance. Also
// every table entry is met by some object of these files (none stale), but for the scene-key
// arrays that only long scenes write as datasets; and every dataset whose units are "steps",
// "count" or "index" is stored as an integer (README "Output": counts are integers).
#include "src/core/errors.hpp"
#include "src/io/file_schema.hpp"
#include "src/io/hdf5_file.hpp"
#include "src/io/jam_file.hpp"
#include "src/io/packing_file.hpp"
#include "src/protocols/compress.hpp"
#include "src/protocols/jam.hpp"
#include "src/protocols/tile.hpp"
#include "src/run/run_scene.hpp"
#include "src/run/signals.hpp"
#include "src/scene/scene.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

using namespace granudiff;
namespace fs = std::filesystem;

namespace {

fs::path scratch() {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / "granudiff_test_file_schema";
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

const fs::path kScenes = fs::path(GRANUDIFF_SOURCE_DIR) / "studies" / "scenes";

std::vector<std::string> scene_names() {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(kScenes))
    if (e.path().extension() == ".toml") out.push_back(e.path().stem().string());
  std::sort(out.begin(), out.end());
  return out;
}

// Every observer on, at sizes a run of a few thousand steps reaches (the second field interval
// is longer than the run: /fields/interval_end).
const std::vector<std::string> kObservers = {
    "run.trajectory_every=500", "pdf.every=10",          "pdf.lags=[100, 500]",
    "traces.every=50",          "displacement.every=10", "fields.intervals=[500, 100000]"};

// Per scene, what keeps its run to about a second; a scene not listed runs 2000 steps as given.
const std::map<std::string, std::vector<std::string>> kShorter = {
    {"agitated",
     {"system.n=60", "run.steps=2000", "agitation.calibration_warmup=0",
      "agitation.calibration_block=200", "agitation.calibration_tolerance=0.2"}},
    {"liquid", {"system.n=100", "system.box=[11.4, 20.4]", "run.steps=2000"}},
    {"free-langevin", {"system.n=50", "run.steps=2000"}},
    // 20000 steps: the disks touch at step 5000 and part at 6600 (/collision).
    {"two-disk", {"integrator.stepper=\"arkode\""}},
};

SceneEdits edits_of(const std::vector<std::string>& a, const std::vector<std::string>& b = {}) {
  SceneEdits e;
  for (const auto* list : {&a, &b})
    for (const std::string& s : *list)
      e.set(s);
  return e;
}

std::string run_file(const std::string& name) {
  const auto shorter = kShorter.find(name);
  SceneEdits e = shorter != kShorter.end() ? edits_of(kObservers, shorter->second)
                                           : edits_of(kObservers, {"run.steps=2000"});
  const Scene scene = load_scene((kScenes / (name + ".toml")).string(), e);
  RunOptions o;
  o.out = (scratch() / (name + ".h5")).string();
  o.force = true;
  run_scene(scene, o);
  return o.out;
}

// A run stopped at step 1000 and resumed with a smaller dt (/resumes); /displacement and /pdf
// off, which refuse a dt change in production.
std::string resumed_file() {
  const std::string scene = "[system]\nn = 40\nbox = [12.0, 12.0]\n[agitation]\nGamma = 6.0\n"
                            "[initial]\nplacement = \"random\"\n[run]\nsteps = 2000\nseed = 3\n"
                            "checkpoint_every = 500\n[displacement]\nevery = 0\n[pdf]\nevery = 0\n";
  RunOptions o;
  o.out = (scratch() / "resumed.h5").string();
  o.force = true;
  o.interrupt_at = 1000;
  CHECK_THROWS_AS(run_scene(parse_scene(scene, {}), o), Interrupted);
  RunOptions again;
  again.out = o.out;
  again.resume = true;
  run_scene(parse_scene(scene, SceneEdits{"integrator.dt=2.5e-4"}), again);
  return o.out;
}

Scene small_packing_scene(ScenePurpose purpose, const std::vector<std::string>& extra = {}) {
  return load_scene((kScenes / "agitated.toml").string(), edits_of({"system.n=60"}, extra),
                    purpose);
}

std::string packing_file() {
  const Scene scene = small_packing_scene(ScenePurpose::prepare);
  const PreparedPacking p = prepare_packing(packing_params(scene), *scene.phi, {});
  const std::string path = (scratch() / "packing.h5").string();
  fs::remove(path);
  write_packing(path, p.record, p.log, scene.resolved);
  return path;
}

// A tiled copy of `source` (a packing file, or a run file: then with velocities and spins).
std::string tiled_file(const std::string& source, const std::string& name) {
  std::string kind;
  const PackingRecord p = read_start(source, kind, "packing");
  const std::string path = (scratch() / name).string();
  fs::remove(path);
  write_tiled_packing(path, tile_packing(p, 2, 1), source, 2, 1, p.position.cols(),
                      p.preparation_key);
  return path;
}

std::string jam_file() {
  const Scene scene = small_packing_scene(ScenePurpose::jam, {"jam.seeds=2"});
  const std::string path = (scratch() / "jam.h5").string();
  fs::remove(path);
  write_jam(path, measure_jamming(packing_params(scene), scene.jam, {}), scene.jam,
            scene.prepare.dphi, scene.resolved);
  return path;
}

// Datasets of these units hold counts: they must be integers in the file.
bool is_count_unit(const std::string& units) {
  return units == "steps" || units == "count" || units == "index";
}

bool is_integer_dataset(hid_t dataset) {
  const h5::Handle type(H5Dget_type(dataset), H5Tclose, "H5Dget_type");
  return H5Tget_class(type.get()) == H5T_INTEGER;
}

std::string text_attribute(hid_t object, const char* name) {
  if (H5Aexists(object, name) <= 0) return "";
  return h5::read_string_attribute(object, name);
}

// Walks a file; returns one line per object whose units or description is missing, empty, or not
// its table entry's, or a count dataset not stored as an integer. `met` collects the table entries
// the file's objects matched, `counts` the paths of the count datasets checked.
std::string problems_of(const std::string& path, std::set<const ObjectSchema*>& met,
                        std::set<std::string>& counts) {
  std::string problems;
  const auto check = [&](hid_t object, const std::string& p) {
    const std::string units = text_attribute(object, "units");
    const std::string description = text_attribute(object, "description");
    const ObjectSchema* s = find_schema(p);
    if (s) met.insert(s);
    if (units.empty()) problems += p + ": no units\n";
    if (description.empty()) problems += p + ": no description\n";
    if (!s)
      problems += p + ": no entry in src/io/file_schema.cpp\n";
    else if (units != s->units || description != s->description)
      problems += p + ": attributes are not its table entry's\n";
    if (H5Iget_type(object) == H5I_DATASET && is_count_unit(units)) {
      counts.insert(p);
      if (!is_integer_dataset(object)) problems += p + ": units " + units + " but not an integer\n";
    }
  };
  const h5::Handle file = h5::open_file_readonly(path);
  const auto walk = [&](const auto& self, hid_t group, const std::string& at) -> void {
    for (const std::string& name : h5::members(group)) {
      const std::string p = (at == "/" ? "/" : at + "/") + name;
      const h5::Handle object(H5Oopen(group, name.c_str(), H5P_DEFAULT), H5Oclose, "H5Oopen");
      check(object.get(), p);
      if (H5Iget_type(object.get()) == H5I_GROUP) self(self, object.get(), p);
    }
  };
  const h5::Handle root = h5::open_group(file.get(), "/");
  check(root.get(), "/");
  walk(walk, root.get(), "/");
  return problems;
}

} // namespace

TEST_CASE("file schema: patterns match one component, exact entries first", "[schema]") {
  CHECK(schema_matches("/fields/interval_<k>", "/fields/interval_0"));
  CHECK(schema_matches("/fields/interval_<k>/position", "/fields/interval_end/position"));
  CHECK_FALSE(schema_matches("/fields/interval_<k>", "/fields/interval_"));
  CHECK_FALSE(schema_matches("/jam/seed_<s>", "/jam/seed"));
  CHECK_FALSE(schema_matches("/jam/seed_<s>", "/jam/seed_1/phi"));
  REQUIRE(find_schema("/fields/interval_end") != nullptr);
  CHECK(find_schema("/fields/interval_end")->path == "/fields/interval_end");
  CHECK(find_schema("/nothing") == nullptr);
}

TEST_CASE("file schema: every object of every output file is described by its table entry, and "
          "every entry is used",
          "[schema]") {
  std::vector<std::string> files;
  for (const std::string& name : scene_names())
    files.push_back(run_file(name));
  const std::string packing = packing_file();
  const std::string tiled_run = tiled_file(files.front(), "tiled-run.h5");
  for (const std::string& path :
       {resumed_file(), packing, tiled_file(packing, "tiled.h5"), tiled_run, jam_file()})
    files.push_back(path);
  std::set<const ObjectSchema*> met;
  std::set<std::string> counts;
  for (const std::string& path : files) {
    INFO(path);
    CHECK(problems_of(path, met, counts) == "");
  }
  // The integer check saw the step datasets of every series (so it is not empty).
  for (const char* step : {"/thermo/step", "/trajectory/step", "/traces/step", "/resumes/step"}) {
    INFO(step);
    CHECK(counts.count(step) == 1);
  }
  // Scene-key arrays become datasets only beyond 64 numbers (initial.position and
  // initial.velocity are nested arrays: always datasets, in two-disk.toml).
  const std::set<std::string> long_scenes_only = {
      "/parameters/initial.omega", "/parameters/pdf.lags", "/parameters/fields.intervals"};
  std::string unused;
  for (const ObjectSchema& s : file_schema())
    if (!met.count(&s) && !long_scenes_only.count(s.path)) unused += s.path + "\n";
  CHECK(unused == "");
}
