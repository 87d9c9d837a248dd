#include "src/observables/displacement.hpp"

#include "src/core/block_stats.hpp"
#include "src/core/errors.hpp"
#include "src/core/lag_grid.hpp"
#include "src/core/threads.hpp"
#include "src/io/file_schema.hpp"
#include "src/scene/observer_params.hpp"
#include "src/scene/reader.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace granudiff {

namespace {

const Key kEvery{"displacement.every", derived("run.check_every"),
                 "sample positions for the displacement moments every k steps, >= 0 (0: none)"};
const Key kPointsPerDecade{"displacement.points_per_decade", 8,
                           "lags per decade of the displacement moments, 1 to 20"};
const Key kFitWindow{"displacement.fit_window",
                     derived("[] (the decade of lags ending at the longest lag <= run / 16)"),
                     "[t0, t1]: the lags of the D line fit, 0 < t0 < t1 in time units; t1 also "
                     "ends the crossover fit"};
const Key kDiffusiveTolerance{"displacement.diffusive_tolerance", 0.05,
                              "not_diffusive when the log slope of <d^2> over the fit window "
                              "differs from 1 by more than max(this, 2 errors); 0 to 1"};

const ObserverSection kSection{"displacement",
                               "displacement moments and diffusion (group /displacement)",
                               [](Reader& in, const ObserverContext& c) -> std::any {
                                 return read_displacement(in, c.check_every);
                               },
                               ObserverSection::Commands::every};

// The description of /displacement (src/io/file_schema.hpp).
const FileSchemaEntries kSchema{[](const FileSchemaEntries::Add& add) {
  using namespace schema_units;
  // /displacement: all disks, and small/ (the first N/2) and large/ (the rest).
  add("/displacement",
      "lag_time in time units (lag_steps x integrator.dt); d2 in length^2, d4 length^4, d6 "
      "length^6; every: steps; points_per_decade, samples: count; D, D_error, D_seed, "
      "D_seed_error: length^2/time; D_fit_range, eta2_fit_range, t_cross: time; slope, "
      "slope_error, x, x_error, eta2, eta2_error: 1; A, A_error: length^2/time^eta2; "
      "D_upper_bound: 0 or 1; *definition, species: text",
      "displacement moments over a logarithmic grid of lags (centre of mass removed) and the "
      "diffusion numbers fitted to them (README \"Output\", /displacement)");
  add("/displacement/lag_time", "time", "[lag] lag_steps x integrator.dt");
  add("/displacement/lag_steps", "steps", "[lag] lag of each point");
  add("/displacement/origins", "count", "[lag] time origins averaged at each lag");
  for (const std::string species : {"", "/small", "/large"}) {
    const std::string p = "/displacement" + species;
    const std::string of = species.empty()       ? "all disks"
                           : species == "/small" ? "the small disks (first N/2)"
                                                 : "the large disks (the rest)";
    if (!species.empty()) add(p, kGroup, "the moments of " + of + ", on the lags of /displacement");
    add(p + "/d2", "length^2", "[lag] <d^2>, " + of);
    add(p + "/d2_error", "length^2", "[lag] error of d2 from the time blocks of origins");
    add(p + "/d2x", "length^2", "[lag] <d_x^2>, " + of);
    add(p + "/d2y", "length^2", "[lag] <d_y^2>, " + of);
    add(p + "/d4", "length^4", "[lag] <d^4>, " + of);
    add(p + "/d4_error", "length^4", "[lag] error of d4 from the time blocks of origins");
    add(p + "/d6", "length^6", "[lag] <d^6>, " + of);
    add(p + "/alpha2", "1", "[lag] non-Gaussian parameter <d^4> / (2 <d^2>^2) - 1 (2D), " + of);
    add(p + "/d2_raw", "length^2", "[lag] <d^2> without the centre of mass removed, " + of);
    add(p + "/d4_raw", "length^4", "[lag] <d^4> without the centre of mass removed, " + of);
  }
  add("/displacement/blocks",
      "block_samples: count (samples of displacement.every); definition: text",
      "means over the origins of each time block, all disks, for refits with the same errors");
  add("/displacement/blocks/d2", "length^2", "[block, lag] block means of <d^2>");
  add("/displacement/blocks/d4", "length^4", "[block, lag] block means of <d^4>");
  add("/displacement/blocks/origins", "count", "[block, lag] origins of each block and lag");
}};

} // namespace

DisplacementParams read_displacement(Reader& in, std::int64_t check_every) {
  DisplacementParams p;
  p.every = in.integer(kEvery, check_every);
  in.require(p.every >= 0, kEvery, double(p.every), "must be >= 0 steps (0: no observer)");
  p.points_per_decade = static_cast<int>(in.integer(kPointsPerDecade));
  in.require(p.points_per_decade >= 1 && p.points_per_decade <= 20, kPointsPerDecade,
             p.points_per_decade, "must be 1 to 20");
  const std::vector<double> window = in.array(kFitWindow, std::vector<double>{});
  if (!window.empty()) {
    const bool ok =
        window.size() == 2 && window[0] > 0 && window[1] > window[0] && std::isfinite(window[1]);
    if (!ok)
      throw InputError(kFitWindow.name(), in.shown(kFitWindow),
                       "must be [] or [t0, t1] with 0 < t0 < t1 (time units)");
    p.fit.window_t0 = window[0];
    p.fit.window_t1 = window[1];
  }
  p.fit.tolerance = in.number(kDiffusiveTolerance);
  in.require(p.fit.tolerance >= 0 && p.fit.tolerance < 1, kDiffusiveTolerance, p.fit.tolerance,
             "must be >= 0 and < 1");
  return p;
}

// ---- the correlator ----------------------------------------------------------------------------

std::vector<std::int64_t> DisplacementCorrelator::lag_grid(std::int64_t max_lag,
                                                           int points_per_decade) {
  std::vector<std::int64_t> out;
  for (int i = 0;; ++i) {
    const std::int64_t lag = lag_grid_point(i, points_per_decade);
    if (lag > max_lag) break;
    if (out.empty() || lag > out.back()) out.push_back(lag);
  }
  return out;
}

DisplacementCorrelator::DisplacementCorrelator(int n, int points_per_decade)
    : n_(n), ppd_(points_per_decade) {
  ring_.assign(1, Eigen::ArrayXXd::Zero(2, Eigen::Index(n) * kCapacity));
  level_lags_.assign(1, {});
}

void DisplacementCorrelator::add_lag(std::int64_t lag) {
  const int level = lag_level(lag);
  if (level_lags_.size() <= std::size_t(level)) level_lags_.resize(level + 1);
  level_lags_[level].push_back(lags_.size());
  lags_.push_back(lag);
  sums_.resize(lags_.size() * kBlocks * groups * moments, 0.0);
  counts_.resize(lags_.size() * kBlocks, 0);
}

void DisplacementCorrelator::grow(std::int64_t j) {
  // A new level at sample 10^k, seeded with sample 0 (still in the ring of level k - 1).
  if (j > 0 && j == power10(int(ring_.size()))) {
    const std::size_t k = ring_.size();
    ring_.push_back(Eigen::ArrayXXd::Zero(2, Eigen::Index(n_) * kCapacity));
    ring_[k].leftCols(n_) = ring_[k - 1].leftCols(n_);
  }
  // The lags that sample j reaches.
  while (true) {
    const std::int64_t lag = lag_grid_point(next_grid_, ppd_);
    if (lag > j) break;
    if (lags_.empty() || lag > lags_.back()) add_lag(lag);
    ++next_grid_;
  }
  // Blocks: the newest origin of this sample is j - 1; merge pairs until it fits in kBlocks.
  while (j - 1 >= kBlocks * block_) {
    for (std::size_t l = 0; l < lags_.size(); ++l) {
      for (int b = 0; b < kBlocks / 2; ++b) {
        for (int q = 0; q < int(groups) * int(moments); ++q)
          sums_[at(l, b, 0, 0) + q] =
              sums_[at(l, 2 * b, 0, 0) + q] + sums_[at(l, 2 * b + 1, 0, 0) + q];
        counts_[l * kBlocks + b] = counts_[l * kBlocks + 2 * b] + counts_[l * kBlocks + 2 * b + 1];
      }
      for (int b = kBlocks / 2; b < kBlocks; ++b) {
        for (int q = 0; q < int(groups) * int(moments); ++q)
          sums_[at(l, b, 0, 0) + q] = 0;
        counts_[l * kBlocks + b] = 0;
      }
    }
    block_ *= 2;
  }
}

namespace {

// a * b + c rounded as the correlator has always rounded it: fused where the target has FMA (the
// compiler contracted these products into their sums), two roundings where it has not.
inline double mul_add(double a, double b, double c) {
#if defined(__FMA__)
  return std::fma(a, b, c);
#else
  return a * b + c;
#endif
}

// The moment sums of one lag at one sample, per species (m[0]: disks [0, half), m[1]: the rest):
// r the sample, r0 its origin, both 2 x n column-major. No temporaries; every sum runs over the
// disks in increasing order, the centre of mass as Eigen's row mean (sum from disk 0, then / n),
// and each product is fused into its sum exactly where the first correlator's compiled loop
// fused it (mul_add), with contraction off here so that no other product is: the bits are those
// of the plain loop over d = r - r0 (tests/test_displacement.cpp) whatever the compiler makes
// of the loop (it may vectorise the sums in order, never reassociate them).
#if defined(__clang__)
#define GRANUDIFF_NO_CONTRACT
#elif defined(__GNUC__)
#define GRANUDIFF_NO_CONTRACT __attribute__((optimize("fp-contract=off")))
#else
#define GRANUDIFF_NO_CONTRACT
#endif
GRANUDIFF_NO_CONTRACT void lag_sums(const double* __restrict r, const double* __restrict r0, int n,
                                    int half, double (&m)[2][DisplacementCorrelator::moments]) {
#if defined(__clang__)
#pragma clang fp contract(off)
#endif
  double sx = r[0] - r0[0], sy = r[1] - r0[1];
  for (int i = 1; i < n; ++i) {
    sx += r[2 * i] - r0[2 * i];
    sy += r[2 * i + 1] - r0[2 * i + 1];
  }
  const double cx = sx / double(n), cy = sy / double(n);
  for (int s = 0; s < 2; ++s) {
    const int lo = s == 0 ? 0 : half, hi = s == 0 ? half : n;
    double g0 = 0, g1 = 0, g2 = 0, g3 = 0, g4 = 0, g5 = 0, g6 = 0;
    for (int i = lo; i < hi; ++i) {
      const double d0 = r[2 * i] - r0[2 * i], d1 = r[2 * i + 1] - r0[2 * i + 1];
      const double x = d0 - cx, y = d1 - cy;
      const double y2 = y * y, s2 = mul_add(x, x, y2), s4 = s2 * s2;
      const double raw2 = mul_add(d0, d0, d1 * d1);
      g0 = mul_add(x, x, g0);       // <d_x^2>
      g1 += y2;                     // <d_y^2>
      g2 += s2;                     // <d^2>
      g3 += s4;                     // <d^4>
      g4 = mul_add(s4, s2, g4);     // <d^6>
      g5 += raw2;                   // <d^2>_raw
      g6 = mul_add(raw2, raw2, g6); // <d^4>_raw
    }
    const double v[DisplacementCorrelator::moments] = {g0, g1, g2, g3, g4, g5, g6};
    for (int q = 0; q < DisplacementCorrelator::moments; ++q)
      m[s][q] = v[q];
  }
}
#undef GRANUDIFF_NO_CONTRACT

} // namespace

void DisplacementCorrelator::add(const Eigen::Array2Xd& r) {
  if (r.cols() != n_) throw std::logic_error("displacement correlator: wrong number of disks");
  const std::int64_t j = samples_++;
  grow(j);
  // The rings first (a level's slot of this sample), then the lags that are due: each lag's sums
  // are its own, so the lags run on the threads in any order with the bits of one thread.
  due_.clear();
  for (std::size_t k = 0; k < ring_.size(); ++k) {
    const std::int64_t stride = power10(int(k));
    if (j % stride != 0) break; // a sample of level k + 1 is one of level k
    const std::int64_t slot = j / stride;
    ring_[k].middleCols(Eigen::Index(slot % kCapacity) * n_, n_) = r;
    if (k >= level_lags_.size()) continue;
    for (std::size_t l : level_lags_[k])
      due_.push_back({k, l});
  }
  const int half = n_ / 2;
  const double size[groups] = {double(n_), double(half), double(n_ - half)};
  const long tasks = long(due_.size());
  for_each_task(tasks, n_ >= kParallelMin, [&](long t, int) {
    const auto [k, l] = due_[std::size_t(t)];
    const std::int64_t stride = power10(int(k));
    const std::int64_t lag = lags_[l];
    const std::int64_t origin_slot = j / stride - lag / stride;
    const double* r0 = ring_[k].data() + 2 * (origin_slot % kCapacity) * n_;
    double m[2][moments];
    lag_sums(r.data(), r0, n_, half, m);
    const int b = int((j - lag) / block_);
    for (int q = 0; q < moments; ++q) {
      const double total = m[0][q] + m[1][q];
      sums_[at(l, b, all, q)] += total / size[all];
      if (half > 0) sums_[at(l, b, small, q)] += m[0][q] / size[small];
      sums_[at(l, b, large, q)] += m[1][q] / size[large];
    }
    ++counts_[l * kBlocks + b];
  });
}

std::int64_t DisplacementCorrelator::origins(std::size_t l) const {
  std::int64_t c = 0;
  for (int b = 0; b < kBlocks; ++b)
    c += counts_[l * kBlocks + b];
  return c;
}

double DisplacementCorrelator::mean(std::size_t l, int group, int moment) const {
  double s = 0;
  for (int b = 0; b < kBlocks; ++b)
    s += sums_[at(l, b, group, moment)];
  const std::int64_t c = origins(l);
  return c > 0 ? s / double(c) : NAN;
}

double DisplacementCorrelator::block_mean(std::size_t l, int b, int group, int moment) const {
  const std::int64_t c = counts_[l * kBlocks + b];
  return c > 0 ? sums_[at(l, b, group, moment)] / double(c) : NAN;
}

double DisplacementCorrelator::error(std::size_t l, int group, int moment) const {
  std::vector<double> means;
  for (int b = 0; b < kBlocks; ++b)
    if (counts_[l * kBlocks + b] > 0) means.push_back(block_mean(l, b, group, moment));
  return mean_error(means).error;
}

void DisplacementCorrelator::save(Archive& out) const {
  out.put_ints("shape", {n_, ppd_, block_, samples_, next_grid_});
  out.put_ints("lags", lags_);
  for (std::size_t k = 0; k < ring_.size(); ++k)
    out.put_array("ring_" + std::to_string(k), ring_[k]);
  out.put_reals("sums", sums_);
  out.put_ints("counts", counts_);
}

void DisplacementCorrelator::load(const Archive& in) {
  const std::vector<std::int64_t>& shape = in.get_ints("shape");
  if (shape.size() != 5) throw std::runtime_error("archive: displacement shape has the wrong size");
  *this = DisplacementCorrelator(int(shape[0]), int(shape[1]));
  block_ = shape[2];
  samples_ = shape[3];
  next_grid_ = int(shape[4]);
  for (std::int64_t lag : in.get_ints("lags"))
    add_lag(lag);
  int levels = 1;
  while (samples_ > power10(levels))
    ++levels; // opened at sample 10^k, so present once sample 10^k has been added
  ring_.assign(levels, Eigen::ArrayXXd::Zero(2, Eigen::Index(n_) * kCapacity));
  for (std::size_t k = 0; k < ring_.size(); ++k)
    in.get_array("ring_" + std::to_string(k), ring_[k], 2);
  const std::vector<double>& sums = in.get_reals("sums");
  const std::vector<std::int64_t>& counts = in.get_ints("counts");
  if (sums.size() != sums_.size() || counts.size() != counts_.size())
    throw std::runtime_error("archive: displacement accumulators have the wrong size");
  sums_ = sums;
  counts_ = counts;
}

// ---- the observer ------------------------------------------------------------------------------

bool DisplacementObserver::wants(std::int64_t step) const {
  return params_.every > 0 && step >= first_ && (step - first_) % params_.every == 0;
}

void DisplacementObserver::begin(const ObserverInfo& info, const io::Group*) {
  first_ = info.first_step;
  last_ = info.last_step;
  dt_ = info.dt;
  if (started_) return; // resumed: load() has rebuilt the correlator
  c_ = DisplacementCorrelator(int(info.model.particles().size()), params_.points_per_decade);
  started_ = true;
}

void DisplacementObserver::observe(const Sample& s) {
  if (s.state.step != first_ + c_.samples() * params_.every)
    throw std::logic_error("displacement observer: a sample off its schedule");
  c_.add(s.state.position);
}

void DisplacementObserver::save(Archive& out) const {
  c_.save(out);
}

void DisplacementObserver::load(const Archive& in) {
  c_.load(in);
  started_ = true;
}

DiffusionCurves DisplacementObserver::curves() const {
  using C = DisplacementCorrelator;
  DiffusionCurves out;
  out.run_time = double(last_ - first_) * dt_;
  // The fits' blocks: 8 runs of adjacent blocks of origins (see diffusion_fit.hpp).
  constexpr int fit_blocks = 8;
  int used = 0; // blocks holding origins of the shortest lag, the most of any lag
  if (!c_.lags().empty())
    for (int b = 0; b < C::kBlocks; ++b)
      if (c_.origins(0, b) > 0) used = b + 1;
  out.d2_blocks.assign(fit_blocks, {});
  out.d4_blocks.assign(fit_blocks, {});
  for (std::size_t l = 0; l < c_.lags().size(); ++l) {
    if (c_.origins(l) == 0) continue;
    out.t.push_back(double(c_.lags()[l] * params_.every) * dt_);
    out.d2.push_back(c_.mean(l, C::all, C::d2));
    out.d2_error.push_back(c_.error(l, C::all, C::d2));
    out.d4.push_back(c_.mean(l, C::all, C::d4));
    out.d4_error.push_back(c_.error(l, C::all, C::d4));
    for (int f = 0; f < fit_blocks; ++f) {
      double count = 0, d2 = 0, d4 = 0;
      for (int k = f * used / fit_blocks; k < (f + 1) * used / fit_blocks; ++k) {
        const double o = double(c_.origins(l, k));
        if (o == 0) continue;
        count += o;
        d2 += o * c_.block_mean(l, k, C::all, C::d2);
        d4 += o * c_.block_mean(l, k, C::all, C::d4);
      }
      out.d2_blocks[f].push_back(count > 0 ? d2 / count : NAN);
      out.d4_blocks[f].push_back(count > 0 ? d4 / count : NAN);
    }
  }
  return out;
}

void DisplacementObserver::write(const io::Group& g) const {
  using C = DisplacementCorrelator;
  std::vector<std::size_t> reported;
  for (std::size_t l = 0; l < c_.lags().size(); ++l)
    if (c_.origins(l) > 0) reported.push_back(l);
  std::vector<double> lag_time;
  std::vector<long long> lag_steps, origins;
  for (std::size_t l : reported) {
    lag_steps.push_back(c_.lags()[l] * params_.every);
    lag_time.push_back(double(lag_steps.back()) * dt_);
    origins.push_back(c_.origins(l));
  }
  g.dataset("lag_time", lag_time);
  g.dataset("lag_steps", lag_steps);
  g.dataset("origins", origins);
  const auto moments = [&](const io::Group& h, int group) {
    const auto column = [&](int q, bool error) {
      std::vector<double> v;
      for (std::size_t l : reported)
        v.push_back(error ? c_.error(l, group, q) : c_.mean(l, group, q));
      return v;
    };
    h.dataset("d2", column(C::d2, false));
    h.dataset("d2_error", column(C::d2, true));
    h.dataset("d2x", column(C::dx2, false));
    h.dataset("d2y", column(C::dy2, false));
    h.dataset("d4", column(C::d4, false));
    h.dataset("d4_error", column(C::d4, true));
    h.dataset("d6", column(C::d6, false));
    h.dataset("d2_raw", column(C::d2_raw, false));
    h.dataset("d4_raw", column(C::d4_raw, false));
    std::vector<double> alpha2;
    for (std::size_t l : reported) {
      const double m2 = c_.mean(l, group, C::d2);
      alpha2.push_back(c_.mean(l, group, C::d4) / (2 * m2 * m2) - 1);
    }
    h.dataset("alpha2", alpha2);
  };
  moments(g, C::all);
  moments(g.group("small"), C::small);
  moments(g.group("large"), C::large);

  // The block means of all disks, [block, lag], for refits with the same errors.
  const io::Group blocks = g.group("blocks");
  const std::size_t nl = reported.size(), nb = C::kBlocks;
  std::vector<double> b2, b4;
  std::vector<long long> bo;
  for (std::size_t b = 0; b < nb; ++b)
    for (std::size_t l : reported) {
      b2.push_back(c_.block_mean(l, int(b), C::all, C::d2));
      b4.push_back(c_.block_mean(l, int(b), C::all, C::d4));
      bo.push_back(c_.origins(l, int(b)));
    }
  blocks.dataset("d2", b2, {nb, nl});
  blocks.dataset("d4", b4, {nb, nl});
  blocks.dataset("origins", bo, {nb, nl});
  blocks.attribute("block_samples", (long long)c_.block_samples());
  blocks.attribute("definition",
                   std::string("means of d2, d4 (all disks) over the origins of each time block: "
                               "block b holds origins [b, b + 1) x block_samples (in samples of "
                               "every); NaN where a block holds no origin of the lag"));

  g.attribute("every", (long long)params_.every);
  g.attribute("points_per_decade", (long long)params_.points_per_decade);
  g.attribute("samples", (long long)c_.samples());
  g.attribute("definition",
              std::string("d = r_i(t0 + lag) - r_i(t0) minus the mean of that over all disks "
                          "(centre of mass removed; *_raw without), unwrapped positions; <.> over "
                          "disks and every origin t0 on the lag's level; alpha2 = <d^4> / (2 "
                          "<d^2>^2) - 1 (2D); errors: sd of the 16 to 32 time blocks of origins "
                          "(/displacement/blocks) / sqrt(K)"));
  g.attribute("units", std::string("lag_time in time units (lag_steps x integrator.dt); d2 in "
                                   "length^2, d4 length^4, d6 length^6"));
  g.attribute("species", std::string("small: the first N/2 disks; large: the rest"));

  const DiffusionFit f = fit();
  const CrossoverFit& x = f.crossover;
  g.attribute("D", f.D);
  g.attribute("D_error", f.D_error);
  g.attribute("D_seed", f.D_seed());
  g.attribute("D_seed_error", f.D_seed_error());
  g.attribute("D_method", f.method);
  g.attribute("D_definition",
              std::string("<d^2> = 4 D t (2D Einstein); D is D_crossover where that fit exists "
                          "(D_method = crossover), else D_window (D_method = window); D_seed = "
                          "4 D (the seed's <d^2> ~ D t); errors: the fit repeated on the fit "
                          "blocks, sd / sqrt(K)"));
  g.attribute("D_window", f.D_window);
  g.attribute("D_window_error", f.D_window_error);
  g.attribute("D_fit_range", std::vector<double>{f.t0, f.t1});
  g.attribute("D_window_definition",
              std::string("<d^2> = 4 D t + c, weighted line over D_fit_range "
                          "(displacement.fit_window; default the decade of lags ending at the "
                          "longest lag <= run / 16)"));
  g.attribute("slope", f.slope);
  g.attribute("slope_error", f.slope_error);
  g.attribute("not_diffusive", (long long)(f.not_diffusive ? 1 : 0));
  g.attribute("not_diffusive_definition",
              std::string("1: not diffusive in the fit window, |slope - 1| > max(tolerance, 2 "
                          "slope_error) (slope: of ln <d^2> against ln t over D_fit_range; "
                          "tolerance: displacement.diffusive_tolerance), or no slope"));
  g.attribute("D_crossover", x.D);
  g.attribute("D_crossover_error", x.D_error);
  g.attribute("t_x", x.t_x);
  g.attribute("t_x_error", x.t_x_error);
  g.attribute("eta", x.eta);
  g.attribute("eta_error", x.eta_error);
  g.attribute("beta", x.beta);
  g.attribute("beta_error", x.beta_error);
  g.attribute("crossover_fit_range", std::vector<double>{x.t0, x.t1});
  g.attribute("crossover_rms_log_residual", x.rms_log_residual);
  g.attribute("crossover_definition",
              std::string("<d^2> = 4 D_crossover t (1 + (t_x / t)^beta)^((1 - eta) / beta), "
                          "least squares on ln <d^2> (lags weighted equally) over "
                          "crossover_fit_range: from the first lag past the ballistic regime in "
                          "the lowest 3% of the dip of the local slope below 1 to the end of "
                          "D_fit_range; NaN without a subdiffusive stretch"));
  g.attribute("x", f.d4.exponent);
  g.attribute("x_error", f.d4.exponent_error);
  g.attribute("x_definition", std::string("<d^4> ~ t^x over D_fit_range"));
  g.attribute("eta2", f.subdiffusive.exponent);
  g.attribute("eta2_error", f.subdiffusive.exponent_error);
  g.attribute("A", f.subdiffusive.prefactor);
  g.attribute("A_error", f.subdiffusive.prefactor_error);
  g.attribute("eta2_fit_range", std::vector<double>{f.subdiffusive.t0, f.subdiffusive.t1});
  g.attribute("eta2_definition",
              std::string("<d^2> = A t^eta2 over the longest stretch of >= 3 lag intervals with "
                          "local slope + 2 sigma < 1 and in the lower half of its dip below 1, "
                          "after the ballistic regime; NaN: none"));
  g.attribute("t_cross", f.t_cross);
  g.attribute("t_cross_definition",
              std::string("A t^eta2 = 4 D_window t; NaN without eta2 or when not_diffusive"));
}

} // namespace granudiff
