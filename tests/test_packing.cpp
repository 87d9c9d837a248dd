// Preparation by quasistatic compression (src/protocols/compress.hpp, fire.hpp) and the packing
// file (src/io/packing_file.hpp) that a run starts from with initial.from.
//
// References:
//  - mechanical equilibrium of an unjammed packing: a packing below jamming has no load-bearing
//    contact network, so once relaxed every contact force is of the order of the force tolerance
//    f_tol = 1e-4 (net forces below it): P / Kn below 1e-8 (a pressure floor of f_tol spread over
//    a disk area, 1e-4 / 2e5 = 5e-10 times a few contacts per disk) and overlaps below 1e-5
//    (R_i + R_j) (a Hertz contact carrying f_tol has delta = (f_tol / Kn)^{2/3} = 6e-7, so 1e-5
//    allows a chain of ~60 f_tol). Without relaxation a compression step of 0.01 leaves overlaps
//    of order 1e-3.
//  - determinism: placement and FIRE draw nothing but the placement stream keyed by run.seed,
//    so the same seed must give the same packing bit for bit, and another seed another packing.
#include "src/core/errors.hpp"
#include "src/io/packing_file.hpp"
#include "src/protocols/compress.hpp"
#include "src/run/run_scene.hpp"
#include "src/scene/scene.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <string>

using namespace granudiff;
namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

Scene packing_scene(int n, double phi, std::uint64_t seed) {
  const std::string text = "[system]\nn = " + std::to_string(n) + "\nphi = " + std::to_string(phi) +
                           "\n[run]\nseed = " + std::to_string(seed) + "\n";
  return parse_scene(text, {}, "packing test", ScenePurpose::prepare);
}

fs::path scratch(const std::string& name) {
  fs::path dir = fs::temp_directory_path() / ("granudiff_test_packing_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

} // namespace

TEST_CASE("prepare: below jamming the relaxed packing carries no pressure and no overlaps",
          "[prepare]") {
  // phi = 0.75 is far below our phi_J (0.81 to 0.83 for mu = 0.1, README "Jamming point").
  const Scene scene = packing_scene(128, 0.75, 7);
  const PreparedPacking p = prepare_packing(packing_params(scene), *scene.phi, {});
  const PackingRecord& r = p.record;
  CHECK(r.phi == Approx(0.75).epsilon(1e-12));
  CHECK(r.lx * r.ly == Approx(scene.disk_area() / 0.75).epsilon(1e-12));
  CHECK(r.lx / r.ly == Approx(57.0 / 102.0).epsilon(1e-12)); // the seed's box shape
  CHECK(r.force_residual < scene.prepare.force_tolerance);
  CHECK(r.pressure / scene.kn < 1e-8);
  CHECK(r.max_overlap < 1e-5);
  // Every step of the protocol was relaxed likewise (the log holds one entry per step).
  REQUIRE(p.log.phi.size() == std::size_t(r.compression_steps + 1));
  for (std::size_t k = 0; k < p.log.phi.size(); ++k) {
    CHECK(p.log.residual[k] < scene.prepare.force_tolerance);
    CHECK(p.log.pressure[k] / scene.kn < 1e-8);
  }
  // Coarse steps of 0.01 from 0.4 to 0.7, then steps of 0.001.
  CHECK(p.log.phi[1] == Approx(0.41).epsilon(1e-12));
  CHECK(p.log.phi[30] == Approx(0.70).epsilon(1e-12));
  CHECK(p.log.phi[31] == Approx(0.701).epsilon(1e-12));
  INFO("P / Kn = " << r.pressure / scene.kn << ", max overlap " << r.max_overlap << ", z "
                   << r.contact_number);
}

TEST_CASE("prepare: the same seed gives the same packing bit for bit, another seed another",
          "[prepare]") {
  const auto prepared = [](std::uint64_t seed) {
    return prepare_packing(packing_params(packing_scene(64, 0.8, seed)), 0.8, {}).record;
  };
  const PackingRecord a = prepared(11), b = prepared(11), c = prepared(12);
  REQUIRE(a.position.cols() == 64);
  CHECK((a.position == b.position).all());
  CHECK(a.lx == b.lx);
  CHECK(a.ly == b.ly);
  REQUIRE(a.pairs.size() == b.pairs.size());
  for (std::size_t k = 0; k < a.pairs.size(); ++k) {
    CHECK(a.pairs[k].i == b.pairs[k].i);
    CHECK(a.pairs[k].j == b.pairs[k].j);
  }
  CHECK(a.history == b.history);
  CHECK(a.pressure == b.pressure);
  // Same box (same N and phi), different disks.
  CHECK(a.lx == c.lx);
  CHECK((a.position - c.position).abs().maxCoeff() > 0.5);
}

TEST_CASE("packing file: a run starts from the packing's box, positions and histories",
          "[prepare]") {
  const fs::path dir = scratch("file");
  const std::string file = (dir / "p.h5").string();
  // Above jamming (0.86 > phi_J), so that frictional contacts carry loaded tangential springs.
  const Scene scene = packing_scene(64, 0.86, 3);
  const PreparedPacking p = prepare_packing(packing_params(scene), *scene.phi, {});
  write_packing(file, p.record, p.log, scene.resolved);
  REQUIRE(fs::exists(file));
  CHECK(!fs::exists(file + ".partial"));

  const PackingRecord back = read_packing(file);
  CHECK((back.position == p.record.position).all());
  CHECK((back.radius == p.record.radius).all());
  CHECK(back.lx == p.record.lx);
  CHECK(back.history == p.record.history);
  CHECK(back.preparation_key == preparation_key(scene.resolved));
  REQUIRE(p.record.pairs.size() > 64); // jammed: about z N / 2 contacts
  double loaded = 0;
  for (double s : back.history)
    loaded = std::max(loaded, std::abs(s));
  CHECK(loaded > 0); // friction was mobilised during the compression

  const std::string run =
      "[system]\nn = 64\nphi = 0.86\n[initial]\nfrom = \"" + file + "\"\n[run]\nsteps = 0\n";
  const Simulation sim = build_simulation(parse_scene(run, {}, "run test"));
  CHECK(sim.model->box().lx == p.record.lx);
  CHECK(sim.model->box().ly == p.record.ly);
  CHECK((sim.state.position == p.record.position).all());
  // Every stored contact is listed with its history.
  std::size_t found = 0;
  for (std::size_t k = 0; k < sim.state.pairs.size(); ++k)
    for (std::size_t q = 0; q < back.pairs.size(); ++q)
      if (sim.state.pairs[k].i == back.pairs[q].i && sim.state.pairs[k].j == back.pairs[q].j) {
        CHECK(sim.state.history[k] == back.history[q]);
        ++found;
      }
  CHECK(found == back.pairs.size());

  // Mismatches are bad input naming the key.
  const auto error_of = [&](const std::string& text) -> std::string {
    try {
      build_simulation(parse_scene(text, {}, "run test"));
    } catch (const InputError& e) {
      return e.what();
    }
    return "(no error thrown)";
  };
  CHECK_THAT(error_of("[system]\nn = 66\n[initial]\nfrom = \"" + file + "\"\n[run]\nsteps = 0\n"),
             Contains("system.n = 66") && Contains("N = 64"));
  CHECK_THAT(error_of("[system]\nn = 64\nphi = 0.85\n[initial]\nfrom = \"" + file +
                      "\"\n[run]\nsteps = 0\n"),
             Contains("system.phi = 0.85") && Contains("0.86"));
  CHECK_THAT(error_of("[system]\nn = 64\nradii = [0.5, 0.8]\n[initial]\nfrom = \"" + file +
                      "\"\n[run]\nsteps = 0\n"),
             Contains("system.radii") && Contains("radii of the packing"));
  CHECK_THAT(error_of("[system]\nn = 64\n[initial]\nfrom = \"" + (dir / "none.h5").string() +
                      "\"\n[run]\nsteps = 0\n"),
             Contains("initial.from") && Contains("no such file"));
  fs::remove_all(dir);
}

TEST_CASE("preparation key: the Hertz law keeps the keys of packings from before contact.normal",
          "[prepare]") {
  // Reference: the key of the same resolved scene with contact.normal taken out, as a packing
  // written before the key existed computed it; another law must change the key.
  const std::string text = "[system]\nn = 10\nphi = 0.5\n[run]\nseed = 3\n";
  const Scene hertz = parse_scene(text, {}, "test", ScenePurpose::prepare);
  toml::table before = hertz.resolved;
  before["contact"].as_table()->erase("normal");
  CHECK(preparation_key(hertz.resolved) == preparation_key(before));
  const Scene hooke =
      parse_scene(text + "[contact]\nnormal = \"hooke\"\n", {}, "test", ScenePurpose::prepare);
  CHECK(preparation_key(hooke.resolved) != preparation_key(before));
  CHECK(preparation_key(hooke.resolved).find("contact.normal=") != std::string::npos);
}
