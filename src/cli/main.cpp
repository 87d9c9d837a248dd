// granudiff command line: `granudiff run SCENE.toml [--set section.key=VALUE]... [--out FILE.h5]`.
// Exit status: 0 success, 2 bad input (one line naming key, value and what is allowed),
// 3 numerically unstable run, 1 anything else.
#include "src/input_error.hpp"
#include "src/io/run_writer.hpp"
#include "src/scene.hpp"
#include "src/simulation.hpp"

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

using namespace granudiff;

namespace {

void print_summary(const Simulation& sim, const RunSummary& r) {
  const Scene& s = sim.scene;
  std::printf("granudiff: %d disks, %lld steps of dt = %g with %s\n", s.n, (long long)s.steps,
              s.integrator.dt, s.integrator.name.c_str());
  if (std::isfinite(r.temperature_error))
    std::printf("  temperature T = m<v^2>/2     %.5g +- %.2g (second half, block error)\n",
                r.temperature, r.temperature_error);
  else
    std::printf(
        "  temperature T = m<v^2>/2     %.5g (too few samples for an error: see run.check_every)\n",
        r.temperature);
  std::printf("  pressure (kinetic + contact) %.5g (contact part %.5g)\n", r.pressure,
              r.pressure_contact);
  std::printf("  mean contact number z        %.4g\n", r.contact_number);
  std::printf("  wall time                    %.3g s\n", r.wall_seconds);
  std::printf("  particle-steps per second    %.3g\n", r.particle_steps_per_second);
  std::printf("  neighbour-list builds        %ld\n", r.neighbour_builds);
}

int run(const std::string& scene_path, const std::vector<std::string>& sets,
        const std::string& out_path) {
  const Scene scene = load_scene(scene_path, sets);
  Simulation sim = build_simulation(scene);
  std::unique_ptr<RunWriter> writer;
  if (!out_path.empty()) {
    writer = std::make_unique<RunWriter>(out_path);
    writer->write_parameters(scene.resolved);
  }
  const RunSummary r = run_simulation(sim, writer.get());
  if (writer) {
    writer->write_summary({{"temperature", r.temperature},
                           {"temperature_error", r.temperature_error},
                           {"pressure", r.pressure},
                           {"pressure_contact", r.pressure_contact},
                           {"contact_number", r.contact_number},
                           {"wall_seconds", r.wall_seconds},
                           {"particle_steps_per_second", r.particle_steps_per_second},
                           {"neighbour_builds", double(r.neighbour_builds)},
                           {"force_evaluations", double(r.force_evaluations)},
                           {"final_time", sim.state.time}});
    writer->write_counters(sim.stepper->counters());
    writer->finish();
  }
  print_summary(sim, r);
  if (writer) std::printf("  wrote %s\n", out_path.c_str());
  return 0;
}

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"granudiff: agitated frictional granular disks"};
  app.require_subcommand(1);
  std::string scene_path, out_path;
  std::vector<std::string> sets;
  CLI::App* run_cmd = app.add_subcommand("run", "run a scene");
  run_cmd->add_option("scene", scene_path, "scene file (TOML)")->required();
  run_cmd->add_option("--set", sets, "override a scene key: section.key=VALUE (TOML value)")
      ->allow_extra_args(false);
  run_cmd->add_option("--out", out_path, "HDF5 output file");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    if (*run_cmd) return run(scene_path, sets, out_path);
  } catch (const InputError& e) {
    std::fprintf(stderr, "granudiff: error: %s\n", e.what());
    return 2;
  } catch (const UnstableRun& e) {
    std::fprintf(stderr, "granudiff: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "granudiff: failure: %s\n", e.what());
    return 1;
  }
  return 0;
}
