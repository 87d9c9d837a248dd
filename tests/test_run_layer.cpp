// The run layer (src/run/run_scene.hpp): observers on the absolute step clock, checkpoint and
// resume. Reference: the uninterrupted run of the same scene and seed, compared bit for bit
// (positions, velocities, spins, histories, observer data); no tolerance.
#include "integrators/stepper.hpp"
#include "src/core/errors.hpp"
#include "src/io/checkpoint_file.hpp"
#include "src/io/hdf5_file.hpp"
#include "src/io/packing_file.hpp"
#include "src/observables/registry.hpp"
#include "src/protocols/compress.hpp"
#include "src/run/run_scene.hpp"
#include "src/run/signals.hpp"
#include "src/scene/scene.hpp"

#include <catch2/catch.hpp>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

using namespace granudiff;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
  fs::path dir = fs::temp_directory_path() / ("granudiff_test_run_layer_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// An agitated frictional liquid: contacts, list rebuilds and histories within a few thousand steps.
std::string liquid(const std::string& stepper, const std::string& extra = "") {
  return "[system]\nn = 120\nbox = [17.0, 17.0]\n[agitation]\ngamma = 1.0\nGamma = 8.0\n"
         "[initial]\nplacement = \"random\"\n[integrator]\nstepper = \"" +
         stepper +
         "\"\n[run]\nsteps = 3000\nseed = 11\ncheck_every = 50\ncheckpoint_every = 700\n" +
         "trajectory_every = 400\n"
         "observers = [\"thermo\", \"pdf\", \"traces\", \"fields\", \"displacement\"]\n" +
         // The displacement observers at small values: lag 2500 has origins every 70 steps.
         "[pdf]\nevery = 10\nlags = [20, 200, 1000, 2500]\n[traces]\nevery = 100\n"
         "[fields]\nintervals = [1000, 5000]\n" +
         extra;
}

// Records every step it is called at; its record is its checkpointed accumulator.
struct Counter final : Observer {
  std::vector<std::int64_t> seen;
  std::vector<std::int64_t>* sink = nullptr; // where the record goes at the end
  std::string name() const override { return "counter"; }
  bool wants(std::int64_t step) const override { return step % 70 == 0; }
  void observe(const Sample& s) override { seen.push_back(s.state.step); }
  void save(Archive& out) const override { out.put_ints("seen", seen); }
  void load(const Archive& in) override { seen = in.get_ints("seen"); }
  void write(const io::Group&) const override {
    if (sink) *sink = seen;
  }
};

RunResult run(const Scene& scene, const std::string& out, std::vector<std::int64_t>* seen,
              bool resume = false, std::int64_t interrupt_at = -1) {
  RunOptions o;
  o.out = out;
  o.resume = resume;
  o.interrupt_at = interrupt_at;
  auto counter = std::make_unique<Counter>();
  counter->sink = seen;
  o.extra_observers.push_back(std::move(counter));
  return run_scene(scene, o);
}

// The datasets of the displacement observers in two run files, compared bit for bit; returns
// the straight run's datasets by path for further checks.
std::map<std::string, h5::DoubleArray> require_same_observer_output(const std::string& a,
                                                                    const std::string& b) {
  const std::vector<std::string> paths = {"pdf/lag_steps",
                                          "pdf/lag_time",
                                          "pdf/origins",
                                          "pdf/samples",
                                          "pdf/scale",
                                          "pdf/bin_edges",
                                          "pdf/x",
                                          "pdf/y",
                                          "pdf/counts_x",
                                          "pdf/counts_y",
                                          "pdf/outside_x",
                                          "pdf/outside_y",
                                          "pdf/isotropy",
                                          "traces/disk",
                                          "traces/time",
                                          "traces/step",
                                          "traces/d2",
                                          "traces/d2_raw",
                                          "fields/interval_steps",
                                          "fields/interval_time",
                                          "fields/interval_0/position",
                                          "fields/interval_0/displacement",
                                          "fields/interval_end/position",
                                          "fields/interval_end/displacement",
                                          "fields/interval_end/species",
                                          "fields/interval_end/radius"};
  const h5::Handle fa = h5::open_file_readonly(a), fb = h5::open_file_readonly(b);
  std::map<std::string, h5::DoubleArray> out;
  for (const std::string& p : paths) {
    INFO("dataset /" << p);
    const h5::DoubleArray x = h5::read_doubles(fa.get(), p), y = h5::read_doubles(fb.get(), p);
    CHECK(x.shape == y.shape);
    CHECK(x.data == y.data);
    out[p] = x;
  }
  return out;
}

void require_same_state(const State& a, const State& b) {
  CHECK(a.step == b.step);
  CHECK(a.time == b.time);
  CHECK((a.position == b.position).all());
  CHECK((a.velocity == b.velocity).all());
  CHECK((a.omega == b.omega).all());
  CHECK(a.history == b.history);
  CHECK(a.pairs.size() == b.pairs.size());
}

// The displacement observer's output (/displacement, its species subgroups and fitted numbers)
// in two files, compared bit for bit (NaN included); returns how many values were compared.
std::size_t require_same_displacement(const std::string& a, const std::string& b) {
  const h5::Handle fa = h5::open_file_readonly(a), fb = h5::open_file_readonly(b);
  std::size_t compared = 0;
  for (const char* group : {"/displacement", "/displacement/small", "/displacement/large"}) {
    const h5::Handle ga = h5::open_group(fa.get(), group), gb = h5::open_group(fb.get(), group);
    for (const char* name :
         {"d2", "d2_error", "d2x", "d2y", "d4", "d4_error", "d6", "alpha2", "d2_raw", "d4_raw"}) {
      const std::vector<double> x = h5::read_doubles(ga.get(), name).data;
      const std::vector<double> y = h5::read_doubles(gb.get(), name).data;
      INFO(group << "/" << name);
      REQUIRE(x.size() == y.size());
      CHECK(std::memcmp(x.data(), y.data(), x.size() * sizeof(double)) == 0);
      compared += x.size();
    }
  }
  const h5::Handle ga = h5::open_group(fa.get(), "/displacement");
  const h5::Handle gb = h5::open_group(fb.get(), "/displacement");
  CHECK(h5::read_ints(ga.get(), "origins").data == h5::read_ints(gb.get(), "origins").data);
  CHECK(h5::read_ints(ga.get(), "lag_steps").data == h5::read_ints(gb.get(), "lag_steps").data);
  for (const char* name : {"D", "D_error", "x", "x_error"}) {
    const double x = h5::read_double_attribute(ga.get(), name);
    const double y = h5::read_double_attribute(gb.get(), name);
    INFO(name << ": " << x << " and " << y);
    CHECK(std::memcmp(&x, &y, sizeof x) == 0);
  }
  return compared;
}

} // namespace

TEST_CASE("run layer: a run interrupted by SIGTERM and resumed equals the uninterrupted run, bit "
          "for bit, with every stepper",
          "[run]") {
  const std::string stepper = GENERATE(from_range(stepper_names()));
  DYNAMIC_SECTION("stepper " << stepper) {
    const fs::path dir = scratch("resume_" + stepper);
    const Scene scene = parse_scene(liquid(stepper), {}, "run layer test");
    std::vector<std::int64_t> straight_seen, resumed_seen;
    const RunResult straight = run(scene, (dir / "a.h5").string(), &straight_seen);

    const std::string out = (dir / "b.h5").string();
    CHECK_THROWS_AS(run(scene, out, nullptr, false, 1234), Interrupted);
    CHECK(fs::exists(checkpoint_path(out)));
    CHECK_FALSE(fs::exists(out + ".partial")); // the checkpoint holds it all
    CHECK_FALSE(fs::exists(out));
    const RunResult resumed = run(scene, out, &resumed_seen, true);
    CHECK(resumed.resumed_at == 1234);
    require_same_state(straight.sim.state, resumed.sim.state);
    CHECK(straight.force_evaluations == resumed.force_evaluations);
    CHECK(straight.neighbour_builds == resumed.neighbour_builds);
    CHECK(straight.thermo.temperature.mean == resumed.thermo.temperature.mean);
    CHECK(straight.thermo.pressure.mean == resumed.thermo.pressure.mean);
    // The observer ran on the absolute schedule across the resume: steps 0, 70, 140, ...
    REQUIRE(straight_seen.size() == 3000 / 70 + 1);
    for (std::size_t k = 0; k < straight_seen.size(); ++k)
      CHECK(straight_seen[k] == std::int64_t(70 * k));
    CHECK(resumed_seen == straight_seen);
    // The displacement observer (on by default, every run.check_every = 50 steps: 61 samples,
    // 13 lags from 1 to 56 samples, the grid points up to 60) across the resume.
    CHECK(require_same_displacement((dir / "a.h5").string(), out) == 3 * 10 * 13);
    REQUIRE(straight.diffusion);
    REQUIRE(resumed.diffusion);
    CHECK(std::memcmp(&straight.diffusion->D, &resumed.diffusion->D, sizeof(double)) == 0);
    // /pdf, /traces and /fields of the resumed run are those of the straight run, bit for bit;
    // their shapes are the scene's (4 lags of 120 bins, 3000 / 100 + 1 trace samples of 50
    // disks, interval 1000 and one field at the run's end, 3000, for the interval 5000).
    auto d = require_same_observer_output((dir / "a.h5").string(), out);
    CHECK(d["pdf/x"].shape == std::vector<hsize_t>{4, 120});
    CHECK(d["pdf/lag_steps"].data == std::vector<double>{20, 200, 1000, 2500});
    CHECK(d["pdf/origins"].data ==
          std::vector<double>{299, 281, 67, 8}); // floor((3000 - L) / S) + 1
    CHECK(d["traces/d2"].shape == std::vector<hsize_t>{31, 50});
    CHECK(d["fields/interval_steps"].data == std::vector<double>{1000, 3000});
    CHECK(fs::exists(
        checkpoint_path(out))); // kept: the continuation state (README "Extending a run")
    fs::remove_all(dir);
  }
}

TEST_CASE("run layer: a calibrated run interrupted during its calibration resumes inside it",
          "[run]") {
  const fs::path dir = scratch("calibration");
  const Scene scene = parse_scene(
      "[system]\nn = 100\nbox = [16.0, 16.0]\n[agitation]\ngamma = 1.0\ntemperature = 1.0\n"
      "calibration_block = 500\ncalibration_warmup = 2000\ncalibration_tolerance = 0.05\n"
      "[initial]\nplacement = \"random\"\n[run]\nsteps = 2000\nseed = 3\n",
      {}, "run layer test");
  const RunResult straight = run(scene, (dir / "a.h5").string(), nullptr);
  REQUIRE(straight.calibration);
  const std::int64_t middle = straight.calibration->equilibration_steps / 2;
  const std::string out = (dir / "b.h5").string();
  CHECK_THROWS_AS(run(scene, out, nullptr, false, middle), Interrupted);
  const RunResult resumed = run(scene, out, nullptr, true);
  CHECK(resumed.resumed_at == middle);
  REQUIRE(resumed.calibration);
  CHECK(resumed.calibration->Gamma == straight.calibration->Gamma);
  CHECK(resumed.calibration->rounds == straight.calibration->rounds);
  CHECK(resumed.calibration->equilibration_steps == straight.calibration->equilibration_steps);
  require_same_state(straight.sim.state, resumed.sim.state);
  fs::remove_all(dir);
}

TEST_CASE("run layer: a checkpoint of another scene, a corrupted and a truncated one are refused "
          "naming --resume, the output untouched",
          "[run]") {
  const fs::path dir = scratch("refuse");
  const Scene scene = parse_scene(liquid("heun"), {}, "run layer test");
  const std::string out = (dir / "b.h5").string(), checkpoint = checkpoint_path(out);
  CHECK_THROWS_AS(run(scene, out, nullptr, false, 1500), Interrupted);
  REQUIRE(fs::exists(checkpoint));
  const auto refused = [&](const Scene& s) -> std::string {
    try {
      run(s, out, nullptr, true);
    } catch (const InputError& e) {
      return e.what();
    }
    return "(accepted)";
  };
  using Catch::Matchers::Contains;
  CHECK_THAT(refused(parse_scene(liquid("heun"), {"run.seed=12"}, "other")),
             Contains("--resume") && Contains("run.seed is 11 there and 12 here"));
  // One changed byte in the middle of the file.
  const fs::path good = dir / "good.h5";
  fs::copy_file(checkpoint, good);
  {
    std::fstream f(checkpoint, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(fs::file_size(checkpoint) / 2));
    f.put('\x5a');
  }
  CHECK_THAT(refused(scene), Contains("--resume") && Contains("fails its checksum"));
  // Truncated.
  fs::copy_file(good, checkpoint, fs::copy_options::overwrite_existing);
  fs::resize_file(checkpoint, fs::file_size(good) - 100);
  CHECK_THAT(refused(scene), Contains("--resume") && Contains("truncated"));
  CHECK_FALSE(fs::exists(out));
  CHECK_FALSE(fs::exists(out + ".partial"));
  fs::remove_all(dir);
}

TEST_CASE("run layer: a scene at system.phi without initial.from prepares its packing in-process, "
          "with the bits of prepare then run from the packing file",
          "[run]") {
  const fs::path dir = scratch("in_process");
  const std::string scene = "[system]\nn = 64\nphi = 0.8\n[agitation]\ngamma = 1.0\nGamma = 20.0\n"
                            "[run]\nsteps = 1000\nseed = 5\n";
  // prepare, then a run from the file
  const Scene prep = parse_scene(scene, {}, "prepare", ScenePurpose::prepare);
  const PreparedPacking p = prepare_packing(packing_params(prep), *prep.phi, {});
  const std::string file = (dir / "p.h5").string();
  write_packing(file, p.record, p.log, prep.resolved);
  RunOptions from_file;
  const RunResult a =
      run_scene(parse_scene(scene + "[initial]\nfrom = \"" + file + "\"\n", {}, "run"), from_file);
  // the scene as written
  RunOptions as_written;
  const RunResult b = run_scene(parse_scene(scene, {}, "run"), as_written);
  CHECK(b.prepared);
  CHECK_FALSE(a.prepared);
  require_same_state(a.sim.state, b.sim.state);
  CHECK(a.sim.model->box().lx == b.sim.model->box().lx);
  CHECK(a.thermo.pressure.mean == b.thermo.pressure.mean);
  fs::remove_all(dir);
}

TEST_CASE("run layer: run.equilibrate runs unmeasured steps before production, and "
          "agitation.Gamma_from takes the calibrated Gamma of an earlier run file",
          "[run]") {
  const fs::path dir = scratch("equilibrate");
  const std::string base = "[system]\nn = 60\nbox = [12.0, 12.0]\n[initial]\nplacement = "
                           "\"random\"\n[run]\nsteps = 1000\nseed = 9\n";
  // A calibrated run, its file the source of Gamma.
  const std::string calibrated = (dir / "cal.h5").string();
  RunOptions o1;
  o1.out = calibrated;
  const RunResult cal = run_scene(
      parse_scene(base + "[agitation]\ngamma = 1.0\ntemperature = 1.0\ncalibration_block = 500\n"
                         "calibration_warmup = 0\ncalibration_tolerance = 0.1\n",
                  {}, "cal"),
      o1);
  REQUIRE(cal.calibration);
  // From it: equilibrate 700 steps at its Gamma, then production.
  RunOptions o2;
  const RunResult r = run_scene(
      parse_scene(base + "[agitation]\ngamma = 1.0\nGamma_from = \"" + calibrated + "\"\n",
                  {"run.equilibrate=700"}, "from"),
      o2);
  CHECK(r.Gamma == cal.calibration->Gamma); // exactly the frozen value
  CHECK(r.Gamma_source == calibrated);
  CHECK(r.first_step == 700);
  CHECK(r.last_step == 1700);
  CHECK(r.sim.state.step == 1700);
  CHECK(r.thermo.samples == 5); // steps 1200 .. 1700 every 100: the second half of production
  fs::remove_all(dir);
}

TEST_CASE("run layer: run.observers accepts exactly the names of the registry's listed rows",
          "[run]") {
  // Reference: the registry's rows chosen by the list (listable_observers), which register what
  // the scene accepts: each parses alone, all together in the registry's order, and a name of
  // another row (trajectory, chosen by its own key) or of none is refused naming the key.
  const std::vector<std::string> names = listable_observers();
  REQUIRE(names == std::vector<std::string>{"thermo", "pdf", "traces", "fields", "displacement"});
  const auto parse = [](const std::string& list) {
    return parse_scene("[system]\nn = 4\nbox = [10, 10]\n[initial]\nplacement = \"random\"\n"
                       "[run]\nsteps = 1\nseed = 1\nobservers = " +
                           list + "\n",
                       SceneEdits{});
  };
  std::string all;
  for (const std::string& n : names) {
    INFO(n);
    CHECK(parse("[\"" + n + "\"]").observers == std::vector<std::string>{n});
    all += (all.empty() ? "\"" : ", \"") + n + "\"";
  }
  CHECK(parse("[" + all + "]").observers == names);
  for (const char* other : {"trajectory", "collision", "bogus"}) {
    INFO(other);
    CHECK_THROWS_WITH(parse(std::string("[\"") + other + "\"]"),
                      Catch::Matchers::StartsWith("run.observers = "));
  }
}
