#include "src/observables/diffusion_fit.hpp"

#include "src/core/block_stats.hpp"

#include <gsl/gsl_fit.h>

namespace granudiff {

namespace {

struct Line {
  double intercept = NAN, slope = NAN;
};

// Weighted straight line through (x[k], y[k]) for k in [lo, hi]; NaN unless every y is finite.
Line fit_line(const std::vector<double>& x, const std::vector<double>& y,
              const std::vector<double>& w, std::size_t lo, std::size_t hi) {
  Line out;
  const std::size_t m = hi - lo + 1;
  if (hi < lo || m < 2) return out;
  for (std::size_t k = lo; k <= hi; ++k)
    if (!std::isfinite(y[k]) || !std::isfinite(w[k])) return out;
  double c0, c1, c00, c01, c11, chi2;
  gsl_fit_wlinear(x.data() + lo, 1, w.data() + lo, 1, y.data() + lo, 1, m, &c0, &c1, &c00, &c01,
                  &c11, &chi2);
  out.intercept = c0;
  out.slope = c1;
  return out;
}

// The fit of the whole curve and the spread of the block fits.
struct Fitted {
  Line line;
  MeanError slope, intercept; // error from the blocks; mean of the whole curve's fit
};

// transform: y -> fitted ordinate (identity or log); x given.
template <class F>
Fitted fit_with_blocks(const std::vector<double>& x, const std::vector<double>& y,
                       const std::vector<double>& y_error,
                       const std::vector<std::vector<double>>& blocks, std::size_t lo,
                       std::size_t hi, F transform, bool relative_weights) {
  Fitted out;
  std::vector<double> ty(y.size()), w(y.size());
  for (std::size_t k = 0; k < y.size(); ++k) {
    ty[k] = transform(y[k]);
    const double e = relative_weights ? y_error[k] / y[k] : y_error[k];
    w[k] = (std::isfinite(e) && e > 0) ? 1 / (e * e) : NAN;
  }
  out.line = fit_line(x, ty, w, lo, hi);
  std::vector<double> slopes, intercepts;
  for (const std::vector<double>& b : blocks) {
    std::vector<double> tb(b.size());
    for (std::size_t k = 0; k < b.size(); ++k)
      tb[k] = transform(b[k]);
    const Line l = fit_line(x, tb, w, lo, hi);
    if (std::isfinite(l.slope)) {
      slopes.push_back(l.slope);
      intercepts.push_back(l.intercept);
    }
  }
  out.slope = {out.line.slope, mean_error(slopes).error};
  out.intercept = {out.line.intercept, mean_error(intercepts).error};
  return out;
}

double log_or_nan(double v) {
  return v > 0 ? std::log(v) : NAN;
}

} // namespace

DiffusionFit fit_diffusion(const DiffusionCurves& c) {
  DiffusionFit f;
  const std::size_t L = c.t.size();
  if (L < 3) return f;
  std::vector<double> lt(L);
  for (std::size_t k = 0; k < L; ++k)
    lt[k] = std::log(c.t[k]);
  const auto identity = [](double v) { return v; };

  // The long-time range.
  std::size_t hi = L;
  for (std::size_t k = 0; k < L; ++k)
    if (c.t[k] <= c.run_time / 16 * (1 + 1e-12)) hi = k;
  if (hi < L) {
    std::size_t lo = hi;
    while (lo > 0 && c.t[lo - 1] >= c.t[hi] / 10 * (1 - 1e-12))
      --lo;
    if (hi - lo + 1 >= 3) {
      f.t0 = c.t[lo];
      f.t1 = c.t[hi];
      const Fitted d = fit_with_blocks(c.t, c.d2, c.d2_error, c.d2_blocks, lo, hi, identity, false);
      f.D = d.slope.mean / 4;
      f.D_error = d.slope.error / 4;
      const Fitted s = fit_with_blocks(lt, c.d2, c.d2_error, c.d2_blocks, lo, hi, log_or_nan, true);
      f.slope = s.slope.mean;
      f.slope_error = s.slope.error;
      f.slope_below_one = f.slope + 2 * f.slope_error < 1;
      const Fitted x = fit_with_blocks(lt, c.d4, c.d4_error, c.d4_blocks, lo, hi, log_or_nan, true);
      f.d4 = {x.slope.mean,
              x.slope.error,
              std::exp(x.intercept.mean),
              std::exp(x.intercept.mean) * x.intercept.error,
              f.t0,
              f.t1};
    }
  }

  // The subdiffusive stretch: local slopes s_k between lags k and k + 1.
  std::vector<double> s(L - 1), sigma(L - 1);
  for (std::size_t k = 0; k + 1 < L; ++k) {
    const double dl = lt[k + 1] - lt[k];
    s[k] = (log_or_nan(c.d2[k + 1]) - log_or_nan(c.d2[k])) / dl;
    const double r0 = c.d2_error[k] / c.d2[k], r1 = c.d2_error[k + 1] / c.d2[k + 1];
    sigma[k] = std::sqrt(r0 * r0 + r1 * r1) / dl;
  }
  std::size_t first = 0;
  while (first < s.size() && !(s[first] < 1))
    ++first; // the ballistic regime
  double s_min = 1;
  for (std::size_t k = first; k < s.size(); ++k)
    if (s[k] < s_min) s_min = s[k];
  const double threshold = s_min + (1 - s_min) / 2; // the lower half of the dip below 1
  const auto in_stretch = [&](std::size_t k) {
    return std::isfinite(sigma[k]) && s[k] + 2 * sigma[k] < 1 && s[k] <= threshold;
  };
  std::size_t best_lo = 0, best_n = 0, k = first;
  while (k < s.size()) {
    if (!in_stretch(k)) {
      ++k;
      continue;
    }
    std::size_t e = k;
    while (e < s.size() && in_stretch(e))
      ++e;
    if (e - k > best_n) best_lo = k, best_n = e - k;
    k = e;
  }
  if (best_n >= 3) {
    const std::size_t lo = best_lo, hi2 = best_lo + best_n; // lags lo..hi2
    const Fitted p = fit_with_blocks(lt, c.d2, c.d2_error, c.d2_blocks, lo, hi2, log_or_nan, true);
    const double A = std::exp(p.intercept.mean);
    f.subdiffusive = {p.slope.mean, p.slope.error, A, A * p.intercept.error, c.t[lo], c.t[hi2]};
    if (f.D > 0 && f.subdiffusive.exponent < 1)
      f.t_cross = std::pow(A / (4 * f.D), 1 / (1 - f.subdiffusive.exponent));
  }
  return f;
}

} // namespace granudiff
