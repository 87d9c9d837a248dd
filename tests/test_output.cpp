// The HDF5 run file: layout, every resolved scene key, unwrapped trajectories, no file that
// looks whole after a failed run, each value written once, and files of schema_version 2 read.
// Reference: the layout in src/io/output_file.hpp, src/run/run_scene.cpp and README "Output"; the
// trajectory is checked against the state the run itself reached, the final state against the last
// frame.
#include "src/io/hdf5_file.hpp"
#include "src/io/output_file.hpp"
#include "src/io/packing_file.hpp"
#include "src/io/run_file.hpp"
#include "src/run/run_scene.hpp"
#include "src/scene/scene.hpp"
#include "tests/problems/kicked_packing.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <hdf5.h>
#include <map>
#include <set>
#include <string>
#include <vector>

using namespace granudiff;
namespace fs = std::filesystem;

namespace {

fs::path scratch_dir(const std::string& name) {
  fs::path dir = fs::temp_directory_path() / ("granudiff_test_output_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// A disk moving in +x crosses the periodic boundary during the run.
const char* kScene = R"(
[system]
n = 3
box = [6.0, 6.0]
[contact]
mu = 0.2
[initial]
position = [[5.5, 1.0], [1.0, 4.0], [3.0, 4.0]]
velocity = [[2.0, 0.0], [0.0, 0.0], [0.0, 0.0]]
[integrator]
dt = 1e-3
[run]
steps = 1000
trajectory_every = 100
)";

std::vector<hsize_t> shape_of(hid_t file, const char* path) {
  hid_t set = H5Dopen2(file, path, H5P_DEFAULT);
  REQUIRE(set >= 0);
  hid_t space = H5Dget_space(set);
  std::vector<hsize_t> dims(H5Sget_simple_extent_ndims(space));
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  H5Sclose(space);
  H5Dclose(set);
  return dims;
}

std::vector<double> read_all(hid_t file, const char* path, std::size_t count) {
  std::vector<double> out(count);
  hid_t set = H5Dopen2(file, path, H5P_DEFAULT);
  REQUIRE(H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) >= 0);
  H5Dclose(set);
  return out;
}

} // namespace

TEST_CASE("run file: every resolved key and the unwrapped F x N x 2 trajectory - renamed when "
          "complete",
          "[output]") {
  const fs::path dir = scratch_dir("layout");
  const std::string path = (dir / "run.h5").string();
  const Scene scene = parse_scene(kScene, {}, "output test");
  RunOptions options;
  options.out = path;
  // An observer that checks, mid-run, that only the partial file exists.
  bool partial = false, whole = true;
  struct Spy final : Observer {
    std::string path;
    bool *partial = nullptr, *whole = nullptr;
    std::string name() const override { return "spy"; }
    bool wants(std::int64_t step) const override { return step == 500; }
    void observe(const Sample&) override {
      *partial = fs::exists(path + ".partial");
      *whole = fs::exists(path);
    }
    void save(Archive&) const override {}
    void load(const Archive&) override {}
    void write(const io::Group&) const override {}
  };
  auto spy = std::make_unique<Spy>();
  spy->path = path;
  spy->partial = &partial;
  spy->whole = &whole;
  options.extra_observers.push_back(std::move(spy));
  const RunResult result = run_scene(scene, options);
  const Simulation& sim = result.sim;
  CHECK(partial); // the Spy itself is gone with the run: it wrote into these
  CHECK_FALSE(whole);
  REQUIRE(fs::exists(path));
  CHECK_FALSE(fs::exists(path + ".partial"));

  hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(file >= 0);
  hid_t params = H5Gopen2(file, "parameters", H5P_DEFAULT);
  REQUIRE(params >= 0);
  // Every key the scene resolved (defaults included) is there, as attribute or dataset.
  int written = 0;
  for (auto&& [section, node] : scene.resolved)
    for (auto&& [name, value] : *node.as_table()) {
      const std::string key = std::string(section.str()) + "." + std::string(name.str());
      CAPTURE(key);
      CHECK(
          (H5Aexists(params, key.c_str()) > 0 || H5Lexists(params, key.c_str(), H5P_DEFAULT) > 0));
      ++written;
    }
  CHECK(written >= 20); // defaults were filled in, not only the keys of the file
  double kn = 0;
  hid_t attr = H5Aopen(params, "contact.kn", H5P_DEFAULT);
  H5Aread(attr, H5T_NATIVE_DOUBLE, &kn);
  H5Aclose(attr);
  CHECK(kn == 2e5);
  H5Gclose(params);

  // 11 frames (steps 0, 100, ..., 1000) of 3 disks.
  CHECK(shape_of(file, "/trajectory/time") == std::vector<hsize_t>{11});
  CHECK(shape_of(file, "/trajectory/position") == std::vector<hsize_t>{11, 3, 2});
  CHECK(shape_of(file, "/trajectory/velocity") == std::vector<hsize_t>{11, 3, 2});
  CHECK(shape_of(file, "/trajectory/omega") == std::vector<hsize_t>{11, 3});
  const auto time = read_all(file, "/trajectory/time", 11);
  const auto pos = read_all(file, "/trajectory/position", 11 * 3 * 2);
  CHECK(time.back() == Approx(1.0).epsilon(1e-12));
  // Last frame equals the final state; disk 0 crossed x = 6 and is stored unwrapped
  // (5.5 + 2 * 1.0 = 7.5 exactly for a free disk).
  CHECK(pos[10 * 6 + 0] == sim.state.position(0, 0));
  CHECK(pos[10 * 6 + 0] == Approx(7.5).epsilon(1e-12));
  CHECK(pos[10 * 6 + 5] == sim.state.position(1, 2)); // [frame 10][disk 2][y]
  // The final state is always in the file, whatever trajectory_every.
  CHECK(shape_of(file, "/final/position") == std::vector<hsize_t>{3, 2});
  const auto last = read_all(file, "/final/position", 6);
  for (int k = 0; k < 6; ++k)
    CHECK(last[k] == pos[10 * 6 + k]);
  // The thermo series: one sample every run.check_every = 100 steps after the first.
  CHECK(shape_of(file, "/thermo/temperature") == std::vector<hsize_t>{10});
  H5Fclose(file);
  fs::remove_all(dir);
}

TEST_CASE("run file: a writer destroyed before finish() leaves no file behind", "[output]") {
  const fs::path dir = scratch_dir("failed");
  const std::string path = (dir / "run.h5").string();
  try {
    OutputFile writer(path, "run");
    writer.write_parameters(parse_scene(kScene, {}, "output test").resolved);
    throw std::runtime_error("simulated failure mid-run");
  } catch (const std::runtime_error&) {
  }
  CHECK(fs::is_empty(dir));
  fs::remove_all(dir);
}

// /final is written straight from the State (src/io/packing_file.hpp, write_final_group); the
// reference is the State the run returned: read back as a start (initial.from), every array
// equals it exactly, the pairs (int32 in memory, int64 in the file) and their histories included.
TEST_CASE("run file: /final holds the run's final state exactly, pairs and histories included",
          "[output]") {
  const fs::path dir = scratch_dir("final");
  const std::string path = (dir / "kicked.h5").string();
  RunOptions o;
  o.out = path;
  const RunResult r = run_scene(parse_scene(granudiff::test::kKickedPacking, {"run.steps=300"}), o);
  const State& s = r.sim.state;
  REQUIRE(s.pairs.size() > 100);
  REQUIRE(std::count_if(s.history.begin(), s.history.end(), [](double h) { return h != 0; }) > 10);
  std::string kind;
  const PackingRecord f = read_start(path, kind);
  CHECK(kind == "run");
  CHECK((f.position == s.position).all());
  CHECK((f.velocity == s.velocity).all());
  CHECK((f.omega == s.omega).all());
  CHECK((f.radius == r.sim.model->particles().radius).all());
  REQUIRE(f.pairs.size() == s.pairs.size());
  bool same_pairs = true;
  for (std::size_t k = 0; k < f.pairs.size(); ++k)
    same_pairs = same_pairs && f.pairs[k].i == s.pairs[k].i && f.pairs[k].j == s.pairs[k].j;
  CHECK(same_pairs);
  CHECK(f.history == s.history);
  CHECK(f.time == s.time);
  CHECK(f.step == s.step);
  fs::remove_all(dir);
}

namespace {

// The attribute names of one object of a file.
std::set<std::string> attribute_names(const std::string& path, const std::string& object) {
  const h5::Handle file = h5::open_file_readonly(path);
  const h5::Handle o(H5Oopen(file.get(), object.c_str(), H5P_DEFAULT), H5Oclose, "H5Oopen");
  std::set<std::string> names;
  H5Aiterate2(
      o.get(), H5_INDEX_NAME, H5_ITER_INC, nullptr,
      [](hid_t, const char* name, const H5A_info_t*, void* out) -> herr_t {
        static_cast<std::set<std::string>*>(out)->insert(name);
        return 0;
      },
      &names);
  return names;
}

// A calibrated run of the kicked packing (friction, so /final has histories); its file `path`.
RunResult calibrated_run(const std::string& path) {
  SceneEdits e;
  e.unset("agitation.Gamma")
      .set("agitation.temperature=8.0")
      .set("agitation.calibration_warmup=0")
      .set("agitation.calibration_block=200")
      .set("agitation.calibration_tolerance=0.2")
      .set("run.steps=400");
  RunOptions o;
  o.out = path;
  return run_scene(parse_scene(granudiff::test::kKickedPacking, e), o);
}

// A continuation of `from`: its final state (initial.from) and its calibrated Gamma
// (agitation.Gamma_from), 100 steps.
RunResult continuation(const std::string& from) {
  SceneEdits e;
  e.unset("system.box")
      .unset("initial.placement")
      .unset("agitation.Gamma")
      .set("initial.from=\"" + from + "\"")
      .set("agitation.Gamma_from=\"" + from + "\"")
      .set("run.steps=100");
  RunOptions o;
  return run_scene(parse_scene(granudiff::test::kKickedPacking, e), o);
}

// Adds what a run file of schema_version 2 (the binary of 2e4a603) had besides the values of
// version 3: /run box and last_step, /summary final_time, /calibration Gamma, temperature and
// temperature_error, and in /final the thermo copies and the packing placeholders.
void make_version_2(const std::string& path) {
  const h5::Handle file = h5::open_file_readwrite(path);
  const h5::Handle run = h5::open_group(file.get(), "run");
  const h5::Handle summary = h5::open_group(file.get(), "summary");
  const h5::Handle calibration = h5::open_group(file.get(), "calibration");
  const h5::Handle final = h5::open_group(file.get(), "final");
  H5Adelete(file.get(), "schema_version");
  h5::write_attribute(file.get(), "schema_version", 2LL);
  h5::write_attribute(run.get(), "box", h5::read_doubles_attribute(final.get(), "box"));
  h5::write_attribute(run.get(), "last_step", h5::read_int_attribute(final.get(), "step"));
  h5::write_attribute(summary.get(), "final_time", h5::read_double_attribute(final.get(), "time"));
  h5::write_attribute(calibration.get(), "Gamma", h5::read_double_attribute(run.get(), "Gamma"));
  for (const char* name : {"temperature", "temperature_error"})
    h5::write_attribute(calibration.get(), name, h5::read_double_attribute(summary.get(), name));
  for (const char* name : {"pressure", "contact_number"})
    h5::write_attribute(final.get(), name, h5::read_double_attribute(summary.get(), name));
  h5::write_attribute(final.get(), "force_residual", double(NAN));
  h5::write_attribute(final.get(), "max_overlap", double(NAN));
  h5::write_attribute(final.get(), "compression_steps", 0LL);
  h5::write_attribute(final.get(), "relaxation_steps", 0LL);
  h5::write_attribute(final.get(), "preparation_key", std::string());
}

} // namespace

// README "Output", each value once: in the run file's own groups (/run, /summary,
// /calibration, /final) every value sits in one group, and /final has only its state's own
// attributes. Reference: the layout of README "Output" and the values the run returned; exact.
TEST_CASE("run file: each value is written once (schema_version 3), and read from there",
          "[output]") {
  const fs::path dir = scratch_dir("once");
  const std::string path = (dir / "calibrated.h5").string();
  const RunResult r = calibrated_run(path);
  REQUIRE(r.calibration);
  const h5::Handle file = h5::open_file_readonly(path);
  CHECK(h5::read_int_attribute(file.get(), "schema_version") == 3);
  std::map<std::string, std::set<std::string>> names;
  for (const char* g : {"run", "summary", "calibration", "final"})
    names[g] = attribute_names(path, g);
  // How many of the four groups hold each name: one where the value stays, none where removed.
  const std::map<std::string, int> holders = {{"box", 1},
                                              {"Gamma", 1},
                                              {"Gamma_source", 1},
                                              {"temperature", 1},
                                              {"pressure", 1},
                                              {"contact_number", 1},
                                              {"temperature_error", 1},
                                              {"time", 1},
                                              {"step", 1},
                                              {"first_step", 1},
                                              {"force_evaluations", 1},
                                              {"last_step", 0},
                                              {"final_time", 0},
                                              {"force_residual", 0},
                                              {"max_overlap", 0},
                                              {"compression_steps", 0},
                                              {"relaxation_steps", 0},
                                              {"preparation_key", 0}};
  for (const auto& [name, count] : holders) {
    int found = 0;
    std::string where;
    for (const auto& [g, set] : names)
      if (set.count(name)) ++found, where += " /" + g;
    INFO(name << " in" << where);
    CHECK(found == count);
  }
  CHECK(names["final"] == std::set<std::string>{"n", "box", "phi", "energy", "seed", "time", "step",
                                                "units", "description"});
  // Where they stay, the values the run had: /run Gamma is the calibrated Gamma, /final box
  // the model's, /final step production's last.
  const h5::Handle run = h5::open_group(file.get(), "run");
  const h5::Handle final = h5::open_group(file.get(), "final");
  CHECK(h5::read_double_attribute(run.get(), "Gamma") == r.calibration->Gamma);
  CHECK(h5::read_string_attribute(run.get(), "Gamma_source") == "calibrated");
  CHECK(h5::read_doubles_attribute(final.get(), "box") ==
        std::vector<double>{r.sim.model->box().lx, r.sim.model->box().ly});
  CHECK(h5::read_int_attribute(final.get(), "step") == r.last_step);
  // Read back: Gamma_from takes /run Gamma; a start from the file has no preparation values.
  CHECK(read_calibrated_Gamma(path, "agitation.Gamma_from") == r.calibration->Gamma);
  std::string kind;
  const PackingRecord p = read_start(path, kind);
  CHECK(kind == "run");
  CHECK(std::isnan(p.pressure));
  CHECK(std::isnan(p.contact_number));
  CHECK(std::isnan(p.force_residual));
  CHECK(std::isnan(p.max_overlap));
  CHECK(p.compression_steps == 0);
  CHECK(p.relaxation_steps == 0);
  CHECK(p.preparation_key == "");
  CHECK(p.lx == r.sim.model->box().lx);
  fs::remove_all(dir);
}

// A run file of schema_version 2 (its copies added to a file of this build, as
// make_version_2 lists them) is still a start (initial.from) and a Gamma_from. Reference: the
// same file without the copies; the continuations of both are the same run bit for bit, and the
// copies themselves are read where a record has them.
TEST_CASE("run file: a file of schema_version 2, with the copies, is still read by initial.from "
          "and agitation.Gamma_from",
          "[output]") {
  const fs::path dir = scratch_dir("version2");
  const std::string now = (dir / "v3.h5").string(), old = (dir / "v2.h5").string();
  const RunResult r = calibrated_run(now);
  fs::copy_file(now, old);
  make_version_2(old);
  CHECK(attribute_names(old, "final").count("pressure") == 1);
  CHECK(read_calibrated_Gamma(old, "agitation.Gamma_from") == r.calibration->Gamma);
  std::string kind;
  const PackingRecord p = read_start(old, kind);
  CHECK(p.pressure == r.thermo.pressure.mean); // the copy of /summary, read as it is
  CHECK(p.contact_number == r.thermo.contact_number.mean);
  CHECK(std::isnan(p.force_residual));
  const RunResult a = continuation(now), b = continuation(old);
  CHECK(a.Gamma == r.calibration->Gamma);
  CHECK(b.Gamma == a.Gamma);
  CHECK(b.Gamma_source == old);
  CHECK(b.first_step == r.last_step);
  CHECK((b.sim.state.position == a.sim.state.position).all());
  CHECK((b.sim.state.velocity == a.sim.state.velocity).all());
  CHECK(b.sim.state.history == a.sim.state.history);
  fs::remove_all(dir);
}
