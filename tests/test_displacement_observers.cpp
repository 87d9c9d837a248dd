// The displacement observers /pdf, /traces, /fields (src/observables/pdf.hpp, traces.hpp,
// fields.hpp) on a run written to a file. References:
//  - /pdf of free Langevin disks (Gaussian kicks, 2000 disks in a 2000 x 2000 box, area
//    fraction 6e-4: a mean free path of ~800 against displacements ~1, collisions negligible) over
//    one lag equal to the run, hence one time origin and 2000 independent displacements: the
//    discrete dynamics is linear with Gaussian noise, so each component is exactly Gaussian.
//    Pearson chi^2 over the bins with >= 5 expected counts, against the Gaussian of the sample
//    variance, below dof + 5 sqrt(2 dof) (a 5-sigma bound); the histogram's area is 1 - outside /
//    samples to 1e-12; the isotropy measure below 5 (a bin beyond 5 Poisson errors has probability
//    6e-7).
//  - /traces and /fields recomputed from /trajectory (positions at the same steps), to a few
//    ulps of the largest coordinate (the same differences in another order).
#include "src/io/hdf5_file.hpp"
#include "src/observables/pdf.hpp"
#include "src/observables/traces.hpp"
#include "src/run/run_scene.hpp"
#include "src/scene/scene.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <random>
#include <set>

using namespace granudiff;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
  fs::path dir = fs::temp_directory_path() / ("granudiff_test_displacement_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string run_to_file(const std::string& scene_text, const fs::path& dir) {
  const std::string out = (dir / "run.h5").string();
  RunOptions o;
  o.out = out;
  run_scene(parse_scene(scene_text, {}, "displacement observers test"), o);
  return out;
}

double gaussian_cdf(double x, double s) {
  return 0.5 * std::erfc(-x / (s * std::sqrt(2.0)));
}

} // namespace

TEST_CASE("pdf: free Langevin disks give Gaussian P(d_x) and P(d_y), unit area, isotropic",
          "[observables]") {
  const fs::path dir = scratch("pdf");
  const std::string file = run_to_file(
      "[system]\nn = 2000\nbox = [2000.0, 2000.0]\n"
      "[agitation]\ngamma = 1.0\nGamma = 4.0\nnoise = \"gaussian\"\n"
      "[initial]\nplacement = \"random\"\n[run]\nsteps = 2000\nseed = 5\ncheck_every = 100\n"
      "observers = [\"pdf\"]\n[pdf]\nevery = 100\nlags = [2000]\n",
      dir);
  const h5::Handle f = h5::open_file_readonly(file);
  const auto edges = h5::read_doubles(f.get(), "pdf/bin_edges");
  REQUIRE(edges.shape == std::vector<hsize_t>{1, 121});
  const double samples = h5::read_doubles(f.get(), "pdf/samples").data.at(0);
  CHECK(samples == 2000);
  CHECK(h5::read_doubles(f.get(), "pdf/origins").data.at(0) == 1);
  for (const char* c : {"x", "y"}) {
    INFO("component " << c);
    const auto p = h5::read_doubles(f.get(), std::string("pdf/") + c);
    const auto counts = h5::read_doubles(f.get(), std::string("pdf/counts_") + c);
    const double outside = h5::read_doubles(f.get(), std::string("pdf/outside_") + c).data[0];
    double area = 0, var = 0;
    for (std::size_t b = 0; b < 120; ++b) {
      const double w = edges.data[b + 1] - edges.data[b],
                   m = 0.5 * (edges.data[b + 1] + edges.data[b]);
      area += p.data[b] * w;
      var += counts.data[b] * m * m / samples;
    }
    CHECK(area == Approx(1 - outside / samples).margin(1e-12));
    const double s = std::sqrt(var);
    double chi2 = 0;
    int dof = -1; // the variance is fitted
    for (std::size_t b = 0; b < 120; ++b) {
      const double e =
          samples * (gaussian_cdf(edges.data[b + 1], s) - gaussian_cdf(edges.data[b], s));
      if (e < 5) continue;
      chi2 += (counts.data[b] - e) * (counts.data[b] - e) / e;
      ++dof;
    }
    INFO("chi2 " << chi2 << " over " << dof << " degrees of freedom");
    REQUIRE(dof > 20);
    CHECK(chi2 < dof + 5 * std::sqrt(2.0 * dof));
  }
  const double iso = h5::read_doubles(f.get(), "pdf/isotropy").data.at(0);
  CHECK(iso > 0);
  CHECK(iso < 5);
  fs::remove_all(dir);
}

TEST_CASE("traces and fields equal the displacements recomputed from /trajectory",
          "[observables]") {
  const fs::path dir = scratch("traces");
  const int n = 120;
  const std::string file = run_to_file(
      "[system]\nn = 120\nbox = [17.0, 17.0]\n[agitation]\ngamma = 1.0\nGamma = 8.0\n"
      "[initial]\nplacement = \"random\"\n[run]\nsteps = 2000\nseed = 7\ncheck_every = 50\n"
      "trajectory_every = 200\nobservers = [\"traces\", \"fields\"]\n[traces]\nevery = 200\n"
      "[fields]\nintervals = [600, 9000]\n",
      dir);
  const h5::Handle f = h5::open_file_readonly(file);
  const auto pos = h5::read_doubles(f.get(), "trajectory/position"); // [F, N, 2]
  const auto d2 = h5::read_doubles(f.get(), "traces/d2");
  const auto raw = h5::read_doubles(f.get(), "traces/d2_raw");
  const auto disk = h5::read_ints(f.get(), "traces/disk");
  const std::size_t frames = pos.shape.at(0);
  REQUIRE(frames == 11);
  REQUIRE(d2.shape == std::vector<hsize_t>{11, 50});
  REQUIRE(disk.data.size() == 50);
  CHECK(std::set<long long>(disk.data.begin(), disk.data.end()).size() == 50);
  auto x = [&](std::size_t fr, std::size_t i, int c) { return pos.data[(fr * n + i) * 2 + c]; };
  auto com_shift = [&](std::size_t fr, int c) {
    double s = 0;
    for (int i = 0; i < n; ++i)
      s += x(fr, i, c) - x(0, i, c);
    return s / n;
  };
  // A displacement is a difference of positions of size L (the largest coordinate), so the two
  // orders of summation may differ in it by a few ulps of L, not of the displacement: delta =
  // 32 eps L bounds the difference of a component, and of a squared length |d|^2 to first order
  // 2 (|d_x| + |d_y|) delta. A wrong displacement (a missing centre-of-mass shift, a wrong
  // frame) is off by far more than this.
  double big = 0;
  for (double v : pos.data)
    big = std::max(big, std::abs(v));
  const double delta = 32 * std::numeric_limits<double>::epsilon() * big;
  auto near = [&](double got, double ax, double ay) {
    const double want = ax * ax + ay * ay;
    const double bound = 2 * (std::abs(ax) + std::abs(ay)) * delta + 2 * delta * delta;
    INFO("got " << got << " want " << want << " bound " << bound);
    return std::abs(got - want) <= bound;
  };
  for (std::size_t fr = 0; fr < frames; ++fr)
    for (std::size_t k = 0; k < 50; ++k) {
      const std::size_t i = std::size_t(disk.data[k]);
      const double dx = x(fr, i, 0) - x(0, i, 0), dy = x(fr, i, 1) - x(0, i, 1);
      const double cx = dx - com_shift(fr, 0), cy = dy - com_shift(fr, 1);
      CHECK(near(raw.data[fr * 50 + k], dx, dy));
      CHECK(near(d2.data[fr * 50 + k], cx, cy));
    }
  CHECK(d2.data[50 * 5] > 0); // the disks moved
  // Field 0 ends at step 600 = frame 3; field 1 (9000) is beyond the run: one field at its end,
  // frame 10, named interval_end.
  CHECK(h5::read_doubles(f.get(), "fields/interval_steps").data == std::vector<double>{600, 2000});
  CHECK(!h5::exists(f.get(), "fields/interval_1"));
  for (auto [name, fr] :
       {std::pair{"fields/interval_0", 3}, std::pair{"fields/interval_end", 10}}) {
    INFO(name);
    const auto d = h5::read_doubles(f.get(), std::string(name) + "/displacement");
    const auto species = h5::read_ints(f.get(), std::string(name) + "/species");
    REQUIRE(d.shape == std::vector<hsize_t>{hsize_t(n), 2});
    for (int i = 0; i < n; ++i)
      for (int c = 0; c < 2; ++c)
        CHECK(d.data[2 * i + c] ==
              Approx(x(fr, i, c) - x(0, i, c) - com_shift(fr, c)).epsilon(0).margin(delta));
    CHECK(species.data[0] == 0);
    CHECK(species.data[n - 1] == 1);
  }
  fs::remove_all(dir);
}

TEST_CASE("pdf: default lags on the /displacement grid, moments and counts per bin equal brute "
          "force from /trajectory",
          "[observables]") {
  // Reference: <d_x^2>, <d_y^2>, <d_x^4>, <d_y^4> recomputed from /trajectory (every 100 steps,
  // the PDF's own sampling) over the same origins (every sample: spacing max(1, L / 3200) x 100)
  // in the same order of summation: equal to relative 1e-12. The multi-origin histograms
  // counts_x, counts_y and outside_x, outside_y: the same displacements binned by the file's
  // bin_edges (bin b holds edges[b] <= d < edges[b + 1]), equal count for count; the displacements
  // differ from the observer's by a few ulps of the largest coordinate (delta below), so none may
  // lie within delta of an edge (checked) for the counts to be exact. The lags: the half-decade
  // points of the /displacement grid, 10 and 32 samples = 1000 and 3200 steps, each also a
  // /displacement lag; 10000 and longer not reached by the 8000-step run.
  const fs::path dir = scratch("pdf_moments");
  const int n = 120;
  const std::string file = run_to_file(
      "[system]\nn = 120\nbox = [17.0, 17.0]\n[agitation]\ngamma = 1.0\nGamma = 8.0\n"
      "[initial]\nplacement = \"random\"\n[run]\nsteps = 8000\nseed = 3\ncheck_every = 100\n"
      "trajectory_every = 100\nobservers = [\"pdf\", \"displacement\"]\n",
      dir);
  const h5::Handle f = h5::open_file_readonly(file);
  const auto lags = h5::read_ints(f.get(), "pdf/lag_steps").data;
  REQUIRE(lags == std::vector<long long>{1000, 3200});
  const auto grid = h5::read_ints(f.get(), "displacement/lag_steps").data;
  for (long long l : lags)
    CHECK(std::find(grid.begin(), grid.end(), l) != grid.end());
  const auto missing = h5::read_ints(f.get(), "pdf/lags_not_reached").data;
  REQUIRE(!missing.empty());
  CHECK(missing.front() == 10000);
  const auto pos = h5::read_doubles(f.get(), "trajectory/position"); // [F, N, 2]
  REQUIRE(pos.shape.at(0) == 81);
  auto x = [&](std::size_t fr, int i, int c) { return pos.data[(fr * n + i) * 2 + c]; };
  const char* names[4] = {"pdf/d2x", "pdf/d2y", "pdf/d4x", "pdf/d4y"};
  std::vector<double> stored[4];
  for (int q = 0; q < 4; ++q)
    stored[q] = h5::read_doubles(f.get(), names[q]).data;
  const auto origins = h5::read_ints(f.get(), "pdf/origins").data;
  const auto edges = h5::read_doubles(f.get(), "pdf/bin_edges"); // [lag, bins + 1]
  const auto counts_x = h5::read_ints(f.get(), "pdf/counts_x"),  // [lag, bins]
      counts_y = h5::read_ints(f.get(), "pdf/counts_y");
  const auto outside_x = h5::read_ints(f.get(), "pdf/outside_x").data,
             outside_y = h5::read_ints(f.get(), "pdf/outside_y").data;
  REQUIRE(edges.shape.at(0) == lags.size());
  const std::size_t bins = edges.shape.at(1) - 1;
  REQUIRE(counts_x.shape == std::vector<hsize_t>{lags.size(), bins});
  double big = 0;
  for (double v : pos.data)
    big = std::max(big, std::abs(v));
  const double delta = 32 * std::numeric_limits<double>::epsilon() * big;
  for (std::size_t l = 0; l < lags.size(); ++l) {
    const std::size_t L = std::size_t(lags[l] / 100);
    const double* e = &edges.data[l * (bins + 1)];
    std::vector<long long> brute_x(bins, 0), brute_y(bins, 0);
    long long brute_outside_x = 0, brute_outside_y = 0, near_edge = 0;
    auto tally = [&](double d, std::vector<long long>& counts, long long& outside) {
      const double* up = std::upper_bound(e, e + bins + 1, d);
      if (up != e + bins + 1 && *up - d < delta) ++near_edge;
      if (up != e && d - *(up - 1) < delta) ++near_edge;
      if (up == e || up == e + bins + 1)
        ++outside;
      else
        ++counts[std::size_t(up - e) - 1];
    };
    double sum[4] = {};
    std::int64_t count = 0;
    for (std::size_t o = 0; o + L < 81; ++o, ++count) {
      double cx = 0, cy = 0;
      for (int i = 0; i < n; ++i)
        cx += x(o + L, i, 0) - x(o, i, 0), cy += x(o + L, i, 1) - x(o, i, 1);
      cx /= n, cy /= n;
      double m[4] = {};
      for (int i = 0; i < n; ++i) {
        const double dx = x(o + L, i, 0) - x(o, i, 0) - cx, dy = x(o + L, i, 1) - x(o, i, 1) - cy;
        m[0] += dx * dx, m[1] += dy * dy, m[2] += dx * dx * dx * dx, m[3] += dy * dy * dy * dy;
        tally(dx, brute_x, brute_outside_x);
        tally(dy, brute_y, brute_outside_y);
      }
      for (int q = 0; q < 4; ++q)
        sum[q] += m[q] / n;
    }
    INFO("lag " << lags[l]);
    CHECK(origins[l] == count);
    for (int q = 0; q < 4; ++q) {
      INFO(names[q] << ": stored " << stored[q][l] << ", brute force " << sum[q] / count);
      CHECK(stored[q][l] == Approx(sum[q] / count).epsilon(1e-12));
    }
    REQUIRE(near_edge == 0);
    const std::vector<long long> file_x(counts_x.data.begin() + long(l * bins),
                                        counts_x.data.begin() + long((l + 1) * bins)),
        file_y(counts_y.data.begin() + long(l * bins),
               counts_y.data.begin() + long((l + 1) * bins));
    CHECK(file_x == brute_x);
    CHECK(file_y == brute_y);
    CHECK(outside_x[l] == brute_outside_x);
    CHECK(outside_y[l] == brute_outside_y);
    long long binned = 0;
    for (long long c : brute_x)
      binned += c;
    CHECK(binned + brute_outside_x == count * n);
    CHECK(binned > count * n / 2); // most displacements fall in a bin
  }
  fs::remove_all(dir);
}

TEST_CASE("pdf: the bin table finds the bin of std::upper_bound, at and beside every edge",
          "[observables]") {
  // Reference: std::upper_bound over PdfObserver::unit_edges() (the bin b with e[b] <= u <
  // e[b + 1]), for every edge, its neighbours one ulp either side, the midpoints, and 1e5 values
  // spread over [e[0], e[2M]) at random: equal bin for bin.
  const std::vector<double> e = PdfObserver::unit_edges();
  const auto reference = [&](double u) {
    return int(std::upper_bound(e.begin(), e.end(), u) - e.begin()) - 1;
  };
  std::vector<double> u;
  for (std::size_t k = 0; k + 1 < e.size(); ++k) {
    u.push_back(e[k]);
    u.push_back(std::nextafter(e[k], e[k + 1]));
    u.push_back(std::nextafter(e[k + 1], e[k]));
    u.push_back(0.5 * (e[k] + e[k + 1]));
    if (k > 0) u.push_back(std::nextafter(e[k], e[k - 1]));
  }
  u.push_back(0.0);
  u.push_back(-0.0);
  std::mt19937_64 gen(9);
  std::uniform_real_distribution<double> flat(e.front(), e.back());
  for (int i = 0; i < 100000; ++i)
    u.push_back(flat(gen));
  long differ = 0;
  for (double v : u)
    if (v >= e.front() && v < e.back() && PdfObserver::unit_bin(v) != reference(v)) ++differ;
  INFO(differ << " of " << u.size() << " values in another bin than std::upper_bound's");
  CHECK(differ == 0);
}

TEST_CASE("trace disks: min(50, N) distinct disks fixed by the seed", "[observables]") {
  const auto a = choose_trace_disks(1, 1000), b = choose_trace_disks(1, 1000),
             c = choose_trace_disks(2, 1000);
  CHECK(a == b);
  CHECK(a != c);
  CHECK(a.size() == 50);
  CHECK(std::set<int>(a.begin(), a.end()).size() == 50);
  CHECK(a.front() >= 0);
  CHECK(a.back() < 1000);
  CHECK(choose_trace_disks(3, 20) == [] {
    std::vector<int> all(20);
    for (int i = 0; i < 20; ++i)
      all[i] = i;
    return all;
  }());
}
