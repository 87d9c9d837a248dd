// granudiff command line:
//   granudiff run SCENE.toml [--set section.key=VALUE | --unset section.key]... [--out FILE.h5]
//                 [--resume] [--force]   (every command: --force replaces an existing --out)
//   granudiff prepare SCENE.toml [--set ... | --unset ...]... --out PACKING.h5 [--reuse]
//   granudiff jam SCENE.toml [--set ... | --unset ...]... [--out FILE.h5]
//   granudiff export RUN.h5 --format xyz|xdmf [--out FILE]   the trajectory for OVITO / ParaView
//   granudiff export FILE.h5 --format lammps [--out FILE.data] a packing or final state for LAMMPS
//   granudiff tile PACKING.h5 --copies AxB --out OUT.h5        A x B copies side by side
//   granudiff keys        every scene key with its default and meaning
//   granudiff --version
// Exit status: 0 success, 2 bad input (one line naming key, value and what is allowed; also a
// compression or a temperature calibration that cannot succeed), 3 numerically unstable run,
// 1 anything else.
#include "src/core/errors.hpp"
#include "src/core/threads.hpp"
#include "src/core/version.hpp"
#include "src/io/export.hpp"
#include "src/io/export_lammps.hpp"
#include "src/io/jam_file.hpp"
#include "src/io/output_file.hpp"
#include "src/io/packing_file.hpp"
#include "src/protocols/compress.hpp"
#include "src/protocols/jam.hpp"
#include "src/protocols/tile.hpp"
#include "src/run/run_scene.hpp"
#include "src/run/signals.hpp"
#include "src/scene/key_catalogue.hpp"
#include "src/scene/scene.hpp"

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <malloc.h>
#include <memory>
#include <optional>

using namespace granudiff;

namespace {

void print_summary(const Scene& s, const RunResult& r) {
  const ThermoSummary& t = r.thermo;
  std::printf("granudiff: %d disks, %lld steps of dt = %g with %s (steps %lld to %lld)\n", s.n,
              (long long)s.steps, s.integrator.dt, stepper_name(s.integrator.stepper).c_str(),
              (long long)r.first_step, (long long)r.last_step);
  if (std::isfinite(t.temperature.error))
    std::printf("  temperature T = m<v^2>/2     %.5g +- %.2g (second half, block error)\n",
                t.temperature.mean, t.temperature.error);
  else
    std::printf("  temperature T = m<v^2>/2     %.5g (too few samples for an error: see "
                "run.check_every)\n",
                t.temperature.mean);
  if (r.calibration) {
    const CalibrationResult& c = *r.calibration;
    std::printf("  calibrated Gamma (frozen)    %.6g (free-disk guess %.6g; target T = %g)\n",
                c.Gamma, c.Gamma_initial, c.temperature_target);
    std::printf("  calibration                  %lld steps (t = %.4g) in %d rounds\n",
                (long long)c.equilibration_steps, c.equilibration_time, c.rounds);
    if (r.temperature_outside_tolerance)
      std::printf("  warning: the production T misses the target %g by more than "
                  "agitation.calibration_tolerance = %g\n",
                  c.temperature_target, s.agitation->calibration->tolerance);
  } else if (r.Gamma_source != "scene") {
    std::printf("  Gamma                        %.6g (calibrated in %s)\n", r.Gamma,
                r.Gamma_source.c_str());
  }
  std::printf("  pressure (kinetic + contact) %.5g +- %.2g, P / Kn %.4g (contact part %.5g)\n",
              t.pressure.mean, t.pressure.error, t.pressure.mean / s.kn, t.pressure_contact.mean);
  std::printf("  mean contact number z        %.4g\n", t.contact_number.mean);
  if (r.diffusion) {
    const DiffusionFit& d = *r.diffusion;
    if (std::isfinite(d.D))
      std::printf("  diffusion D (<d^2> = 4 D t)  %.5g +- %.2g (%s fit; D_seed = 4 D = %.5g)\n",
                  d.D, d.D_error, d.method.c_str(), d.D_seed());
    else
      std::printf("  diffusion D                  (too few lags: see displacement.every)\n");
    if (std::isfinite(d.crossover.D))
      std::printf(
          "  crossover fit                D %.5g +- %.2g, t_x %.4g, eta %.3g, beta %.3g over "
          "t in [%.4g, %.4g]\n",
          d.crossover.D, d.crossover.D_error, d.crossover.t_x, d.crossover.eta, d.crossover.beta,
          d.crossover.t0, d.crossover.t1);
    if (d.crossover.t_x > d.crossover.t1)
      std::printf("  warning: t_x is beyond the crossover fit's range: D_crossover is an "
                  "extrapolation (README \"The D fit\": run longer)\n");
    if (std::isfinite(d.D_window))
      std::printf("  window line fit              D %.5g +- %.2g over t in [%.4g, %.4g], log slope "
                  "%.3g +- %.2g\n",
                  d.D_window, d.D_window_error, d.t0, d.t1, d.slope, d.slope_error);
    if (d.not_diffusive && std::isfinite(d.slope))
      std::printf("  warning: not diffusive in the fit window (log slope %.3g +- %.2g, not 1 "
                  "within displacement.diffusive_tolerance): the window's D is not the "
                  "long-time D\n",
                  d.slope, d.slope_error);
    if (std::isfinite(d.subdiffusive.exponent)) {
      std::printf("  subdiffusive <d^2> = A t^eta2 eta2 = %.4g +- %.2g over t in [%.4g, %.4g], ",
                  d.subdiffusive.exponent, d.subdiffusive.exponent_error, d.subdiffusive.t0,
                  d.subdiffusive.t1);
      if (std::isfinite(d.t_cross))
        std::printf("t_cross %.4g\n", d.t_cross);
      else
        std::printf("no t_cross (the window is not diffusive)\n");
    }
  }
  const StageSeconds& w = r.seconds;
  std::printf("  wall time                    %.3g s (prepare %.3g, calibration %.3g, "
              "equilibration %.3g, production %.3g)%s\n",
              w.total(), w.prepare, w.calibration, w.equilibration, w.production,
              r.resumed_at >= 0 ? ", over the interrupted and the resumed run" : "");
  std::printf("  particle-steps per second    %.3g (production, %d thread%s; %s)\n",
              r.particle_steps_per_second, thread_count(), thread_count() > 1 ? "s" : "",
              thread_reason().c_str());
  std::printf("  neighbour-list builds        %ld\n", r.neighbour_builds);
}

// --threads: a whole number >= 1, or auto (0).
int parse_threads(const std::string& text) {
  if (text.empty() || text == "auto") return 0;
  const std::string allowed = "a whole number of threads from 1 to 1024, or auto";
  std::size_t used = 0;
  int n = 0;
  try {
    n = std::stoi(text, &used);
  } catch (const std::exception&) {
    throw InputError("--threads", text, allowed);
  }
  if (used != text.size() || n < 1 || n > 1024) throw InputError("--threads", text, allowed);
  return n;
}

// The thread count of a command over `disks` disks, chosen and recorded (README "Threads").
void set_threads(const std::string& text, long disks) {
  use_threads(choose_threads(parse_threads(text), disks));
}

// An existing output is replaced only with --force (and then by the final rename).
void refuse_existing(const std::string& out_path, bool force) {
  if (!force && !out_path.empty() && std::filesystem::exists(out_path))
    throw InputError("--out", out_path,
                     "exists: give --force to replace it (once the new output is complete) or "
                     "another --out");
}

int run(const std::string& scene_path, const SceneEdits& sets, const std::string& out_path,
        bool resume, bool force, bool quiet, const std::string& threads) {
  const Scene scene = load_scene(scene_path, sets);
  set_threads(threads, scene.n);
  RunOptions options;
  options.out = out_path;
  options.resume = resume;
  options.force = force;
  options.progress = !quiet;
  options.log = [](const std::string& line) {
    std::printf("%s\n", line.c_str());
    std::fflush(stdout);
  };
  const RunResult r = run_scene(scene, options);
  if (r.already_finished) return 0;
  print_summary(scene, r);
  if (!out_path.empty()) std::printf("  wrote %s\n", out_path.c_str());
  return 0;
}

void print_step(const CompressionStep& s) {
  const PackingMeasures& m = s.measures;
  std::printf("  %5d  phi %.4f  P %10.4g  z %5.3f  E %10.4g  residual %9.3g  relax %7lld\n",
              s.index, m.phi, m.pressure, m.contact_number, m.energy, m.residual,
              (long long)s.relax_steps);
  std::fflush(stdout);
}

int prepare(const std::string& scene_path, const SceneEdits& sets, const std::string& out_path,
            bool reuse, bool force, const std::string& threads) {
  const Scene scene = load_scene(scene_path, sets, ScenePurpose::prepare);
  set_threads(threads, scene.n);
  if (out_path.empty()) throw InputError("--out", "(missing)", "prepare needs --out PACKING.h5");
  const PackingParams params = packing_params(scene);
  const std::string& key = params.preparation_key;
  if (reuse && std::filesystem::exists(out_path)) {
    try {
      const PackingRecord old = read_packing(out_path, "--out");
      if (old.preparation_key == key && old.granudiff_version == granudiff_version()) {
        std::printf("granudiff prepare: %s is up to date (same preparation parameters and "
                    "granudiff version)\n",
                    out_path.c_str());
        return 0;
      }
    } catch (const InputError&) {
      // not a packing of ours: refused below like any existing file
    }
    if (!force)
      throw InputError("--out", out_path,
                       "exists with other preparation parameters or another granudiff version: "
                       "give --force to replace it (once the new packing is complete) or another "
                       "--out");
  }
  refuse_existing(out_path, force);
  std::printf("granudiff prepare: %d disks, box %.4g x %.4g (phi %.4f) -> phi %.4f in steps of "
              "%g, seed %llu\n",
              scene.n, scene.lx, scene.ly, scene.disk_area() / (scene.lx * scene.ly), *scene.phi,
              scene.prepare.dphi, (unsigned long long)scene.seed);
  std::printf("  %5s  %-10s  %-12s  %-7s  %-12s  %-18s  %s\n", "step", "phi", "pressure", "z",
              "energy/disk", "residual", "FIRE steps");
  const auto start = std::chrono::steady_clock::now();
  int last_percent = -1;
  const PreparedPacking p = prepare_packing(params, *scene.phi, [&](const CompressionStep& s) {
    const int percent = static_cast<int>(std::floor(100 * s.measures.phi + 1e-9));
    if (percent != last_percent || s.measures.phi >= *scene.phi) print_step(s);
    last_percent = percent;
  });
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  write_packing(out_path, p.record, p.log, scene.resolved);
  const PackingRecord& r = p.record;
  std::printf("granudiff prepare: phi %.6f, box %.6g x %.6g\n", r.phi, r.lx, r.ly);
  std::printf("  pressure (contact)           %.5g (P / Kn %.4g)\n", r.pressure,
              r.pressure / scene.kn);
  std::printf("  mean contact number z        %.4g\n", r.contact_number);
  std::printf("  elastic energy per disk      %.4g\n", r.energy);
  std::printf("  force residual               %.3g (tolerance %g)\n", r.force_residual,
              scene.prepare.force_tolerance);
  std::printf("  largest overlap              %.3g (R_i + R_j)\n", r.max_overlap);
  std::printf("  compression steps            %lld, FIRE steps %lld\n", r.compression_steps,
              r.relaxation_steps);
  std::printf("  wall time                    %.3g s\n", seconds);
  std::printf("  wrote %s\n", out_path.c_str());
  return 0;
}

int jam(const std::string& scene_path, const SceneEdits& sets, const std::string& out_path,
        bool force, const std::string& threads) {
  const Scene scene = load_scene(scene_path, sets, ScenePurpose::jam);
  set_threads(threads, scene.n);
  refuse_existing(out_path, force);
  const JamParams& j = scene.jam;
  std::printf("granudiff jam: %d disks, mu = %g, from phi %.4f in steps of %g, %lld seed%s from "
              "%llu; phi_J: P / Kn > %g\n",
              scene.n, scene.mu, scene.disk_area() / (scene.lx * scene.ly), scene.prepare.dphi,
              (long long)j.seeds, j.seeds > 1 ? "s" : "", (unsigned long long)scene.seed,
              j.pressure_threshold);
  double last_pressure = 0;
  const JamResult r =
      measure_jamming(packing_params(scene), j, [&](std::uint64_t, const CompressionStep& s) {
        last_pressure = s.measures.pressure / scene.kn;
      });
  for (const JamCurve& c : r.curves)
    std::printf("  seed %-6llu phi_J %.4f  z_J %.3f  (stopped at phi %.4f, P / Kn %.3g)\n",
                (unsigned long long)c.seed, c.phi_J, c.z_J, c.log.phi.back(),
                c.log.pressure.back());
  (void)last_pressure;
  std::printf("granudiff jam: phi_J = %.4f +- %.4f (mean +- standard error over %zu seeds; "
              "spread %.4f; resolution %g)\n",
              r.phi_J_mean, r.phi_J_error, r.curves.size(), r.phi_J_std, scene.prepare.dphi);
  std::printf("  wall time                    %.3g s\n", r.seconds);
  if (!out_path.empty()) {
    write_jam(out_path, r, j, scene.prepare.dphi, scene.resolved);
    std::printf("  wrote %s\n", out_path.c_str());
  }
  return 0;
}

// The --set and --unset options of a command, in command-line order.
SceneEdits edits_of(const CLI::App& command) {
  SceneEdits edits;
  const CLI::Option* set = command.get_option("--set");
  const CLI::Option* unset = command.get_option("--unset");
  std::size_t sets = 0, unsets = 0;
  for (const CLI::Option* o : command.parse_order()) {
    if (o == set) edits.set(set->results().at(sets++));
    if (o == unset) edits.unset(unset->results().at(unsets++));
  }
  return edits;
}

void add_edit_options(CLI::App* command, std::vector<std::string>& sets,
                      std::vector<std::string>& unsets) {
  command->add_option("--set", sets, "override a scene key: section.key=VALUE (TOML value)")
      ->allow_extra_args(false);
  command
      ->add_option("--unset", unsets,
                   "remove a scene key (section.key) or section; with --set in command-line order")
      ->allow_extra_args(false);
}

// granudiff export: the writers are in src/io/export.hpp.
// Written as OUT.partial and renamed, so a failure leaves an existing OUT as it was.
int export_run(const std::string& run_file, const std::string& format, std::string out,
               bool force) {
  if (!std::filesystem::is_regular_file(run_file))
    throw InputError("run file", run_file, "must be an existing run file (HDF5)");
  if (out.empty())
    out = std::filesystem::path(run_file).replace_extension(format == "xyz"      ? ".xyz"
                                                            : format == "lammps" ? ".data"
                                                                                 : ".xmf");
  refuse_existing(out, force);
  const std::string partial = out + ".partial";
  try {
    if (format == "lammps")
      io::export_lammps(run_file, partial);
    else if (format == "xyz")
      io::export_xyz(run_file, partial);
    else
      io::export_xdmf(run_file, partial);
  } catch (const InputError&) { // lammps: not a packing nor a run file
    std::filesystem::remove(partial);
    throw;
  } catch (const std::runtime_error& e) { // a run file without a trajectory, or not a run file
    std::filesystem::remove(partial);
    throw InputError(e.what());
  }
  std::filesystem::rename(partial, out);
  std::printf("granudiff: wrote %s\n", out.c_str());
  return 0;
}

// granudiff tile: src/protocols/tile.hpp.
int tile(const std::string& source, const std::string& copies, const std::string& out, bool force) {
  const auto [ax, by] = parse_copies(copies);
  refuse_existing(out, force);
  std::string kind;
  const PackingRecord p = read_start(source, kind, "packing");
  if (!recorded_periodic(source))
    throw InputError("packing", "\"" + source + "\"",
                     "was not periodic (system.periodic = false): only periodic packings tile");
  const PackingRecord t = tile_packing(p, ax, by);
  write_tiled_packing(out, t, source, ax, by, p.position.cols(), p.preparation_key);
  std::printf("granudiff tile: %ld disks (%d x %d copies of %ld), box %.6g x %.6g, phi %.6f, "
              "%zu contacts -> %s\n",
              (long)t.position.cols(), ax, by, (long)p.position.cols(), t.lx, t.ly, t.phi,
              t.pairs.size(), out.c_str());
  return 0;
}

// `--set KEY VALUE` (a space for the "="): the one line that says the form that works, instead
// of the parser's "argument was not expected". Empty when the arguments have no such pair.
std::string misspelt_set(int argc, char** argv) {
  for (int k = 1; k + 2 < argc; ++k) {
    const std::string flag = argv[k], key = argv[k + 1], value = argv[k + 2];
    if (flag == "--set" && key.find('=') == std::string::npos && !value.empty() &&
        value.rfind("--", 0) != 0)
      return "--set " + key + " " + value + ": write --set " + key + "=" + value +
             " (a key and its TOML value joined by =)";
  }
  return "";
}

} // namespace

int main(int argc, char** argv) {
  // Large arrays (>= 128 KiB) always come from mmap, so memory freed at a neighbour-list rebuild
  // goes back to the system at once. glibc otherwise raises this threshold after the first large
  // free, later arrays of a run at N = 1e6 come from the heap, and the rebuilds' freed arrays stay
  // resident: 349 instead of 293 bytes per disk peak (studies/bench/PROFILE.md, "Memory").
  mallopt(M_MMAP_THRESHOLD, 128 * 1024);
  CLI::App app{"granudiff: agitated frictional granular disks"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("granudiff ") + version_number() + " (git " +
                                        git_revision() + ")");
  std::string scene_path, out_path;
  std::vector<std::string> sets, unsets;
  CLI::App* run_cmd = app.add_subcommand("run", "run a scene");
  run_cmd->add_option("scene", scene_path, "scene file (TOML)")->required();
  add_edit_options(run_cmd, sets, unsets);
  run_cmd->add_option("--out", out_path, "HDF5 output file");
  bool resume = false, quiet = false;
  run_cmd->add_flag(
      "--resume", resume,
      "continue from the checkpoint beside --out (RUN.checkpoint.h5) if there is one");
  run_cmd->add_flag("--quiet", quiet, "no progress lines on stderr");
  bool force = false;
  const char* force_help = "replace an existing --out (only once the new output is complete)";
  run_cmd->add_flag("--force", force, force_help);
  bool reuse = false;
  CLI::App* prepare_cmd =
      app.add_subcommand("prepare", "place disks at random and compress them to system.phi");
  prepare_cmd->add_option("scene", scene_path, "scene file (TOML)")->required();
  add_edit_options(prepare_cmd, sets, unsets);
  prepare_cmd->add_option("--out", out_path, "packing file (HDF5)")->required();
  prepare_cmd->add_flag("--reuse", reuse,
                        "keep --out if it holds a packing of the same preparation parameters");
  CLI::App* jam_cmd =
      app.add_subcommand("jam", "compress un-agitated packings through jamming: phi_J over seeds");
  jam_cmd->add_option("scene", scene_path, "scene file (TOML)")->required();
  add_edit_options(jam_cmd, sets, unsets);
  jam_cmd->add_option("--out", out_path, "HDF5 file of the compression curves");
  jam_cmd->add_flag("--force", force, force_help);
  prepare_cmd->add_flag("--force", force, force_help);
  std::string export_path, format;
  CLI::App* export_cmd = app.add_subcommand(
      "export",
      "write a run file's trajectory as extended XYZ (OVITO) or an XDMF sidecar (ParaView)");
  export_cmd
      ->add_option("run", export_path,
                   "run file (HDF5) with a /trajectory (lammps: a packing or a run file)")
      ->required();
  export_cmd->add_option("--format", format, "xyz, xdmf or lammps")
      ->required()
      ->check(CLI::IsMember({"xyz", "xdmf", "lammps"}));
  export_cmd->add_option("--out", out_path, "output file (default: RUN with .xyz, .xmf or .data)");
  export_cmd->add_flag("--force", force, force_help);
  std::string tile_path, copies;
  CLI::App* tile_cmd = app.add_subcommand(
      "tile",
      "A x B copies of a periodic packing side by side (large packings without compression)");
  tile_cmd->add_option("packing", tile_path, "packing file (HDF5) or run file")->required();
  tile_cmd->add_option("--copies", copies, "AxB: copies along x and y, A, B >= 1")->required();
  tile_cmd->add_option("--out", out_path, "tiled packing file (HDF5)")->required();
  tile_cmd->add_flag("--force", force, force_help);
  std::string threads;
  for (CLI::App* command : {run_cmd, prepare_cmd, jam_cmd})
    command->add_option("--threads", threads,
                        "threads of the dynamics: N >= 1, or auto (the default: one below " +
                            std::to_string(kThreadedMinDisks) +
                            " disks, else the free cores; OMP_NUM_THREADS when set)");
  CLI::App* keys_cmd =
      app.add_subcommand("keys", "list every scene key with its default and meaning, by section");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (const std::string hint = misspelt_set(argc, argv); !hint.empty()) {
      std::fprintf(stderr, "granudiff: error: %s\n", hint.c_str());
      return 2;
    }
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    if (*keys_cmd) {
      std::fputs(describe_scene_keys().c_str(), stdout);
      return 0;
    }
    // --out must name a file in an existing directory: checked before any work, so that a bad
    // --out leaves nothing behind.
    check_output_path(out_path);
    if (*export_cmd) return export_run(export_path, format, out_path, force);
    if (*tile_cmd) return tile(tile_path, copies, out_path, force);
    if (*run_cmd)
      return run(scene_path, edits_of(*run_cmd), out_path, resume, force, quiet, threads);
    if (*prepare_cmd)
      return prepare(scene_path, edits_of(*prepare_cmd), out_path, reuse, force, threads);
    if (*jam_cmd) return jam(scene_path, edits_of(*jam_cmd), out_path, force, threads);
  } catch (const InputError& e) {
    std::fprintf(stderr, "granudiff: error: %s\n", e.what());
    return 2;
  } catch (const Interrupted& e) {
    std::fprintf(stderr, "granudiff: %s\n", e.what());
    return 128 + e.signal;
  } catch (const UnstableRun& e) {
    std::fprintf(stderr, "granudiff: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "granudiff: failure: %s\n", e.what());
    return 1;
  }
  return 0;
}
