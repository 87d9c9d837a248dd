// The HDF5 run file: layout, every resolved scene key, unwrapped trajectories, and no file that
// looks whole after a failed run. Reference: the layout in src/io/output_file.hpp,
// src/run/run_scene.cpp and README "Output"; the trajectory is checked against the state the run
// itself reached, the final state against the last frame.
#include "src/io/output_file.hpp"
#include "src/io/packing_file.hpp"
#include "src/run/run_scene.hpp"
#include "src/scene/scene.hpp"
#include "tests/problems/kicked_packing.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <hdf5.h>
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
