#include "src/observables/pdf.hpp"

#include "src/core/errors.hpp"
#include "src/core/lag_grid.hpp"
#include "src/core/threads.hpp"
#include "src/io/file_schema.hpp"
#include "src/scene/observer_params.hpp"
#include "src/scene/reader.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace granudiff {

namespace {

const Key kPdfEvery{"pdf.every", derived("run.check_every"),
                    "sampling interval of the displacement PDFs in steps, >= 0 (0: no /pdf)"};
const Key kPdfLags{"pdf.lags",
                   derived("the half-decade points of the /displacement lag grid from 10 "
                           "samples on, multiples of pdf.every"),
                   "lags in steps: increasing positive multiples of pdf.every (a lag longer than "
                   "the run is written once a run reaches it)"};

// The default lags: the points 0, ppd / 2, ppd, 3 ppd / 2, ... of the /displacement lag grid
// (DisplacementCorrelator::lag_grid) from 10 samples of displacement.every on, in steps, that
// are multiples of pdf.every, up to 1e10 steps: independent of run.steps, so that a run extended
// to a longer length has the lags of the longer run (README "Extending a run").
std::vector<double> default_lags(const DisplacementParams& d, std::int64_t every) {
  const std::int64_t unit = d.every > 0 ? d.every : every;
  std::vector<double> out;
  for (int m = 2;; ++m) {
    const int i = int(std::lround(m * d.points_per_decade / 2.0));
    const std::int64_t samples = lag_grid_point(i, d.points_per_decade);
    const double lag = double(samples) * double(unit);
    if (lag > 1e10) return out;
    if (samples >= 10 && std::int64_t(lag) % every == 0 && (out.empty() || lag > out.back()))
      out.push_back(lag);
  }
}

const ObserverSection kSection{"pdf", "displacement distributions P(d_x, t), P(d_y, t) (run only)",
                               [](Reader& in, const ObserverContext& c) -> std::any {
                                 return read_pdf(in, read_displacement(in, c.check_every),
                                                 c.check_every);
                               }};

// The description of /pdf (src/io/file_schema.hpp).
const FileSchemaEntries kSchema{[](const FileSchemaEntries::Add& add) {
  using namespace schema_units;
  add("/parameters/pdf.lags", "steps", "scene key pdf.lags: the PDF lags");
  add("/pdf", "every: steps; origins_per_window: count; isotropy_max: 1; moments_definition: text",
      "single-disk displacement PDFs P(d_x, t), P(d_y, t), centre of mass removed, time-origin "
      "averaged, at the lags the run reached (README \"/pdf in detail\")");
  add("/pdf/lag_steps", "steps", "[L] lag of each PDF");
  add("/pdf/lag_time", "time", "[L] lag_steps x integrator.dt");
  add("/pdf/origins", "count", "[L] time origins of each lag");
  add("/pdf/samples", "count", "[L] displacements per component: origins x N");
  add("/pdf/scale", "length", "[L] sigma_L, rms component of the first origin: the bins' unit");
  add("/pdf/bin_edges", "length", "[L, 121] bin edges, +-sigma_L u_k");
  add("/pdf/x", "1/length", "[L, 120] density of d_x (unit area when nothing is outside)");
  add("/pdf/y", "1/length", "[L, 120] density of d_y (unit area when nothing is outside)");
  add("/pdf/counts_x", "count", "[L, 120] raw counts of d_x");
  add("/pdf/counts_y", "count", "[L, 120] raw counts of d_y");
  add("/pdf/outside_x", "count", "[L] d_x beyond the last edge");
  add("/pdf/outside_y", "count", "[L] d_y beyond the last edge");
  add("/pdf/isotropy", "1", "[L] largest |c_x - c_y| / sqrt(c_x + c_y) over the bins");
  add("/pdf/d2x", "length^2", "[L] <d_x^2> of the same displacements, exact");
  add("/pdf/d2y", "length^2", "[L] <d_y^2> of the same displacements, exact");
  add("/pdf/d4x", "length^4", "[L] <d_x^4> of the same displacements, exact");
  add("/pdf/d4y", "length^4", "[L] <d_y^4> of the same displacements, exact");
  add("/pdf/lags_not_reached", "steps", "lags of pdf.lags longer than the run");
}};

} // namespace

PdfParams read_pdf(Reader& in, const DisplacementParams& displacement, std::int64_t check_every) {
  PdfParams p;
  p.every = in.integer(kPdfEvery, check_every);
  in.require(p.every >= 0, kPdfEvery, double(p.every), "must be >= 0 (0: no /pdf)");
  if (p.every == 0) return p;
  const std::vector<double> lags = in.array(kPdfLags, default_lags(displacement, p.every));
  for (double l : lags) {
    const std::string allowed =
        "must be increasing multiples of pdf.every = " + std::to_string(p.every);
    if (!(l > 0 && l == std::floor(l) && l < 9e18) || std::int64_t(l) % p.every != 0 ||
        (!p.lags.empty() && std::int64_t(l) <= p.lags.back()))
      throw InputError(kPdfLags.name(), in.shown(kPdfLags), allowed);
    p.lags.push_back(std::int64_t(l));
  }
  return p;
}

std::vector<double> PdfObserver::unit_edges() {
  const double h = 0.075, a = 0.05 / h;
  std::vector<double> e(2 * kHalfBins + 1);
  for (int k = 0; k <= kHalfBins; ++k) {
    const double u = a * std::sinh(k * h);
    e[kHalfBins + k] = u;
    e[kHalfBins - k] = -u;
  }
  return e;
}

PdfObserver::PdfObserver(const PdfParams& params) : every_(params.every) {
  for (std::int64_t l : params.lags) {
    Lag lag;
    lag.steps = l;
    lag.spacing = every_ * std::max<std::int64_t>(1, l / (every_ * kOrigins));
    lag.counts_x.assign(2 * kHalfBins, 0);
    lag.counts_y.assign(2 * kHalfBins, 0);
    lags_.push_back(std::move(lag));
  }
}

bool PdfObserver::wants(std::int64_t step) const {
  return step >= first_ && (step - first_) % every_ == 0;
}

void PdfObserver::begin(const ObserverInfo& info, const io::Group*) {
  first_ = info.first_step;
  last_ = info.last_step;
  dt_ = info.dt;
  n_ = info.model.particles().size();
}

namespace {

// The bin of u among the unit edges (PdfObserver::unit_edges): b with e[b] <= u < e[b + 1], as
// std::upper_bound would give it, found from a table of the bin at the start of each cell of a
// uniform grid finer than the narrowest bin (one edge at most per cell) and corrected by the
// edges themselves: the comparisons decide, so the bin is exact. u must lie in [e[0], e[2M]).
class BinTable {
public:
  BinTable() : edges_(PdfObserver::unit_edges()) {
    lo_ = edges_.front();
    const int cells = int(std::ceil((edges_.back() - lo_) / kCell)) + 1;
    table_.resize(cells);
    for (int c = 0; c < cells; ++c) {
      const double u = std::min(lo_ + c * kCell, edges_[edges_.size() - 2]);
      table_[c] =
          std::uint8_t(std::upper_bound(edges_.begin(), edges_.end(), u) - edges_.begin() - 1);
    }
  }
  int operator()(double u) const {
    const int c = std::clamp(int((u - lo_) * (1 / kCell)), 0, int(table_.size()) - 1);
    int b = table_[c];
    while (u >= edges_[b + 1])
      ++b;
    while (u < edges_[b])
      --b;
    return b;
  }

private:
  static constexpr double kCell = 0.01; // the narrowest bin, at the centre: 0.05
  std::vector<double> edges_;
  double lo_ = 0;
  std::vector<std::uint8_t> table_;
};

} // namespace

int PdfObserver::unit_bin(double u) {
  static const BinTable table;
  return table(u);
}

void PdfObserver::accumulate(Lag& lag, const Eigen::Array2Xd& d) {
  if (lag.scale == 0) {
    const double rms = std::sqrt(d.square().sum() / double(d.size()));
    lag.scale = rms > 0 && std::isfinite(rms) ? rms : 1.0;
  }
  static const std::vector<double> unit = unit_edges();
  auto bin = [&](double v) -> int { // -1: outside
    const double u = v / lag.scale;
    if (!(u >= unit.front() && u < unit.back())) return -1;
    return unit_bin(u);
  };
  double m[kMoments] = {};
  for (Eigen::Index i = 0; i < d.cols(); ++i) {
    const double x = d(0, i), y = d(1, i);
    const int bx = bin(x), by = bin(y);
    bx < 0 ? ++lag.outside_x : ++lag.counts_x[bx];
    by < 0 ? ++lag.outside_y : ++lag.counts_y[by];
    const double x2 = x * x, y2 = y * y;
    m[0] += x2, m[1] += y2, m[2] += x2 * x2, m[3] += y2 * y2;
  }
  for (int q = 0; q < kMoments; ++q)
    lag.moments[q] += m[q] / double(d.cols()); // per-origin disk mean, as /displacement
  ++lag.origins;
}

void PdfObserver::observe(const Sample& s) {
  const std::int64_t t = s.state.step;
  const Eigen::Array2Xd& r = s.state.position;
  // The lags whose oldest origin closes now, each on its own (lags share nothing): on the
  // threads in any order, each with a scratch displacement of its thread (no allocation).
  closing_.clear();
  for (std::size_t k = 0; k < lags_.size(); ++k)
    if (!lags_[k].ring.empty() && lags_[k].ring.front().first + lags_[k].steps == t)
      closing_.push_back(k);
  const long count = long(closing_.size());
  const bool threaded = count > 1 && r.cols() >= kParallelMin;
  scratch_.resize(threaded ? std::size_t(thread_count()) : 1);
  for_each_task(count, threaded, [&](long c, int part) {
    Lag& lag = lags_[closing_[std::size_t(c)]];
    Eigen::Array2Xd& d = scratch_[std::size_t(part)];
    d = r - lag.ring.front().second;
    const Eigen::Array2d com = d.rowwise().mean();
    d.colwise() -= com;
    accumulate(lag, d);
  });
  // Then the rings: a closed origin's snapshot is reused for the next one opened.
  for (std::size_t k : closing_) {
    spare_.push_back(std::move(lags_[k].ring.front().second));
    lags_[k].ring.pop_front();
  }
  for (Lag& lag : lags_) {
    if ((t - first_) % lag.spacing != 0) continue;
    if (spare_.empty()) {
      lag.ring.emplace_back(t, r);
    } else {
      lag.ring.emplace_back(t, std::move(spare_.back()));
      spare_.pop_back();
      lag.ring.back().second = r;
    }
  }
}

void PdfObserver::save(Archive& out) const {
  for (std::size_t k = 0; k < lags_.size(); ++k) {
    const Lag& l = lags_[k];
    const std::string p = "lag" + std::to_string(k) + ".";
    std::vector<std::int64_t> steps;
    std::vector<double> pos;
    for (const auto& [step, r] : l.ring) {
      steps.push_back(step);
      pos.insert(pos.end(), r.data(), r.data() + r.size());
    }
    out.put_ints(p + "ring_steps", steps);
    out.put_reals(p + "ring_positions", pos);
    out.put_real(p + "scale", l.scale);
    out.put_ints(p + "counts_x", l.counts_x);
    out.put_ints(p + "counts_y", l.counts_y);
    out.put_ints(p + "tallies", {l.outside_x, l.outside_y, l.origins});
    out.put_reals(p + "moments", std::vector<double>(l.moments, l.moments + kMoments));
  }
}

void PdfObserver::load(const Archive& in) {
  for (std::size_t k = 0; k < lags_.size(); ++k) {
    Lag& l = lags_[k];
    const std::string p = "lag" + std::to_string(k) + ".";
    const auto& steps = in.get_ints(p + "ring_steps");
    const auto& pos = in.get_reals(p + "ring_positions");
    const std::size_t per = steps.empty() ? 0 : pos.size() / steps.size();
    l.ring.clear();
    for (std::size_t j = 0; j < steps.size(); ++j) {
      Eigen::Array2Xd r(2, Eigen::Index(per / 2));
      std::copy(pos.begin() + j * per, pos.begin() + (j + 1) * per, r.data());
      l.ring.emplace_back(steps[j], std::move(r));
    }
    l.scale = in.get_real(p + "scale");
    l.counts_x = in.get_ints(p + "counts_x");
    l.counts_y = in.get_ints(p + "counts_y");
    const auto& t = in.get_ints(p + "tallies");
    if (t.size() != 3 || l.counts_x.size() != 2 * kHalfBins)
      throw std::runtime_error("pdf observer: checkpoint of another layout");
    l.outside_x = t[0], l.outside_y = t[1], l.origins = t[2];
    const auto& m = in.get_reals(p + "moments");
    if (m.size() != kMoments)
      throw std::runtime_error("pdf observer: checkpoint of another layout");
    std::copy(m.begin(), m.end(), l.moments);
  }
}

void PdfObserver::write(const io::Group& g) const {
  std::vector<const Lag*> reported; // the lags the run has reached
  for (const Lag& l : lags_)
    if (l.origins > 0) reported.push_back(&l);
  const std::size_t nl = reported.size(), nb = 2 * kHalfBins;
  const std::vector<double> unit = unit_edges();
  std::vector<long long> lag_steps, origins, samples, cx, cy, ox, oy;
  std::vector<double> lag_time, scale, edges, x, y, iso, moment[kMoments];
  double iso_max = 0;
  for (const Lag* lp : reported) {
    const Lag& l = *lp;
    lag_steps.push_back(l.steps);
    lag_time.push_back(double(l.steps) * dt_);
    origins.push_back(l.origins);
    const double n = double(l.origins) * n_;
    samples.push_back((long long)n);
    scale.push_back(l.scale);
    ox.push_back(l.outside_x);
    oy.push_back(l.outside_y);
    for (int q = 0; q < kMoments; ++q)
      moment[q].push_back(l.moments[q] / double(l.origins));
    double z = 0;
    for (std::size_t b = 0; b < nb; ++b) {
      const double w = l.scale * (unit[b + 1] - unit[b]);
      cx.push_back(l.counts_x[b]);
      cy.push_back(l.counts_y[b]);
      x.push_back(l.counts_x[b] / (n * w));
      y.push_back(l.counts_y[b] / (n * w));
      const double c = double(l.counts_x[b] + l.counts_y[b]);
      if (c > 0) z = std::max(z, std::abs(double(l.counts_x[b] - l.counts_y[b])) / std::sqrt(c));
    }
    for (double u : unit)
      edges.push_back(u * l.scale);
    iso.push_back(z);
    iso_max = std::max(iso_max, z);
  }
  std::vector<long long> not_reached;
  for (const Lag& l : lags_)
    if (l.origins == 0) not_reached.push_back(l.steps);
  g.dataset("lag_steps", lag_steps);
  g.dataset("lag_time", lag_time);
  g.dataset("origins", origins);
  g.dataset("samples", samples);
  g.dataset("scale", scale);
  g.dataset("bin_edges", edges, {nl, nb + 1});
  g.dataset("x", x, {nl, nb});
  g.dataset("y", y, {nl, nb});
  g.dataset("counts_x", cx, {nl, nb});
  g.dataset("counts_y", cy, {nl, nb});
  g.dataset("outside_x", ox);
  g.dataset("outside_y", oy);
  g.dataset("isotropy", iso);
  g.dataset("d2x", moment[0]);
  g.dataset("d2y", moment[1]);
  g.dataset("d4x", moment[2]);
  g.dataset("d4y", moment[3]);
  g.dataset("lags_not_reached", not_reached);
  g.attribute("every", (long long)every_);
  g.attribute("origins_per_window", (long long)kOrigins);
  g.attribute("isotropy_max", iso_max);
  g.attribute("moments_definition",
              std::string("d2x = <d_x^2>, d2y = <d_y^2>, d4x = <d_x^4>, d4y = <d_y^4> of the "
                          "same displacements as the histograms, exact (not binned): mean over "
                          "origins of the mean over disks; for Eq. pdf1, P(d_x) sqrt(d2x) against "
                          "d_x / sqrt(d2x)"));
}

} // namespace granudiff
