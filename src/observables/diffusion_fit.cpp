#include "src/observables/diffusion_fit.hpp"

#include "src/core/block_stats.hpp"

#include <algorithm>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_fit.h>
#include <gsl/gsl_multifit_nlinear.h>

namespace granudiff {

namespace {

// The crossover fit starts at the first lag whose local slope is in the lowest 3% of the dip
// below 1 (README, "The D fit": the ballistic regime's influence has decayed there).
constexpr double kCrossoverStart = 0.03;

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

// ---- the crossover fit ----------------------------------------------------------------------
// Parameters q = (ln D, ln t_x, eta, ln beta); residuals w_k (ln model(t_k) - ln y_k).

double softplus(double z) {
  return z > 0 ? z + std::log1p(std::exp(-z)) : std::log1p(std::exp(z));
}
double logistic(double z) {
  return z >= 0 ? 1 / (1 + std::exp(-z)) : std::exp(z) / (1 + std::exp(z));
}
double beta_of(double log_beta) {
  return std::exp(std::clamp(log_beta, -10.0, 10.0));
}

struct CrossoverData {
  const double* lt; // ln t
  const double* ly; // ln <d^2>
  const double* w;  // weights of the residuals
  std::size_t n;
};

int crossover_f(const gsl_vector* q, void* data, gsl_vector* f) {
  const CrossoverData& d = *static_cast<const CrossoverData*>(data);
  const double lD = gsl_vector_get(q, 0), L = gsl_vector_get(q, 1), eta = gsl_vector_get(q, 2);
  const double beta = beta_of(gsl_vector_get(q, 3));
  for (std::size_t k = 0; k < d.n; ++k) {
    const double lm =
        std::log(4.0) + lD + d.lt[k] + (1 - eta) / beta * softplus(beta * (L - d.lt[k]));
    gsl_vector_set(f, k, d.w[k] * (lm - d.ly[k]));
  }
  return GSL_SUCCESS;
}

int crossover_df(const gsl_vector* q, void* data, gsl_matrix* J) {
  const CrossoverData& d = *static_cast<const CrossoverData*>(data);
  const double L = gsl_vector_get(q, 1), eta = gsl_vector_get(q, 2);
  const double beta = beta_of(gsl_vector_get(q, 3));
  for (std::size_t k = 0; k < d.n; ++k) {
    const double u = L - d.lt[k], z = beta * u, sp = softplus(z), sg = logistic(z);
    gsl_matrix_set(J, k, 0, d.w[k]);
    gsl_matrix_set(J, k, 1, d.w[k] * (1 - eta) * sg);
    gsl_matrix_set(J, k, 2, -d.w[k] * sp / beta);
    gsl_matrix_set(J, k, 3, d.w[k] * (1 - eta) * (sg * u - sp / beta));
  }
  return GSL_SUCCESS;
}

struct CrossoverResult {
  double q[4] = {NAN, NAN, NAN, NAN};
  double chi2 = NAN;
  bool ok() const { return std::isfinite(chi2); }
};

// One trust-region solve from `start` over lags [lo, hi]; not ok() unless it converged to a
// finite fit with eta < 1 (a crossover from subdiffusion).
CrossoverResult solve_crossover(const std::vector<double>& lt, const std::vector<double>& ly,
                                const std::vector<double>& w, std::size_t lo, std::size_t hi,
                                const double start[4]) {
  CrossoverResult out;
  const std::size_t n = hi - lo + 1;
  for (std::size_t k = lo; k <= hi; ++k)
    if (!std::isfinite(ly[k]) || !std::isfinite(w[k])) return out;
  CrossoverData data{lt.data() + lo, ly.data() + lo, w.data() + lo, n};
  gsl_multifit_nlinear_fdf fdf;
  fdf.f = crossover_f;
  fdf.df = crossover_df;
  fdf.fvv = nullptr;
  fdf.n = n;
  fdf.p = 4;
  fdf.params = &data;
  const gsl_multifit_nlinear_parameters fp = gsl_multifit_nlinear_default_parameters();
  gsl_multifit_nlinear_workspace* ws =
      gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &fp, n, 4);
  gsl_vector_const_view q0 = gsl_vector_const_view_array(start, 4);
  gsl_error_handler_t* handler = gsl_set_error_handler_off(); // failures are results here
  int info = 0;
  int status = gsl_multifit_nlinear_init(&q0.vector, &fdf, ws);
  if (status == GSL_SUCCESS)
    status = gsl_multifit_nlinear_driver(500, 1e-10, 1e-10, 1e-12, nullptr, nullptr, &info, ws);
  gsl_set_error_handler(handler);
  if (status == GSL_SUCCESS) {
    const gsl_vector* q = gsl_multifit_nlinear_position(ws);
    const gsl_vector* r = gsl_multifit_nlinear_residual(ws);
    double chi2 = 0;
    for (std::size_t k = 0; k < n; ++k)
      chi2 += gsl_vector_get(r, k) * gsl_vector_get(r, k);
    bool finite = std::isfinite(chi2);
    for (std::size_t i = 0; i < 4; ++i) {
      out.q[i] = gsl_vector_get(q, i);
      finite = finite && std::isfinite(out.q[i]);
    }
    if (finite && out.q[2] < 1 && std::abs(out.q[3]) < 10) out.chi2 = chi2;
  }
  gsl_multifit_nlinear_free(ws);
  return out;
}

// The crossover fit of the whole curve over lags [lo, hi] (several starting sharpnesses, the
// least chi^2 kept) and its block refits (started from it).
CrossoverFit fit_crossover(const DiffusionCurves& c, const std::vector<double>& lt, std::size_t lo,
                           std::size_t hi, double D0, double eta0) {
  CrossoverFit out;
  if (hi < lo + 5) return out; // 4 parameters and at least 2 degrees of freedom
  const std::size_t L = c.t.size();
  std::vector<double> ly(L), w(L);
  for (std::size_t k = 0; k < L; ++k) {
    ly[k] = log_or_nan(c.d2[k]);
    // Every lag counts the same (equal weights in ln <d^2>, lags equally spaced in ln t): with
    // the lags' own errors the shortest lags, a few per mille, would pull the fit onto the
    // model's misfit near the ballistic regime (README, "The D fit").
    w[k] = std::isfinite(c.d2_error[k]) ? 1.0 : NAN;
  }
  if (!(D0 > 0)) D0 = c.d2[hi] / (4 * c.t[hi]);
  if (!(D0 > 0)) return out;
  eta0 = std::isfinite(eta0) ? std::clamp(eta0, 0.05, 0.95) : 0.5;
  // t_x where the stretch's A t^eta0 (through the first lag) meets 4 D0 t, within the range.
  const double A0 = c.d2[lo] / std::pow(c.t[lo], eta0);
  const double tx0 = std::clamp(std::pow(A0 / (4 * D0), 1 / (1 - eta0)), c.t[lo], c.t[hi]);
  CrossoverResult best;
  for (double beta0 : {0.5, 1.0, 2.0, 4.0}) {
    const double start[4] = {std::log(D0), std::log(tx0), eta0, std::log(beta0)};
    const CrossoverResult r = solve_crossover(lt, ly, w, lo, hi, start);
    if (r.ok() && (!best.ok() || r.chi2 < best.chi2)) best = r;
  }
  if (!best.ok()) return out;
  std::vector<double> blocks[4];
  for (const std::vector<double>& b : c.d2_blocks) {
    std::vector<double> lb(b.size());
    for (std::size_t k = 0; k < b.size(); ++k)
      lb[k] = log_or_nan(b[k]);
    const CrossoverResult r = solve_crossover(lt, lb, w, lo, hi, best.q);
    if (!r.ok()) continue;
    blocks[0].push_back(std::exp(r.q[0]));
    blocks[1].push_back(std::exp(r.q[1]));
    blocks[2].push_back(r.q[2]);
    blocks[3].push_back(beta_of(r.q[3]));
  }
  out.D = std::exp(best.q[0]);
  out.t_x = std::exp(best.q[1]);
  out.eta = best.q[2];
  out.beta = beta_of(best.q[3]);
  out.D_error = mean_error(blocks[0]).error;
  out.t_x_error = mean_error(blocks[1]).error;
  out.eta_error = mean_error(blocks[2]).error;
  out.beta_error = mean_error(blocks[3]).error;
  out.t0 = c.t[lo];
  out.t1 = c.t[hi];
  out.rms_log_residual = std::sqrt(best.chi2 / double(hi - lo + 1));
  return out;
}

} // namespace

double CrossoverFit::model(double t, double D, double t_x, double eta, double beta) {
  return 4 * D * t * std::pow(1 + std::pow(t_x / t, beta), (1 - eta) / beta);
}

DiffusionFit fit_diffusion(const DiffusionCurves& c, const DiffusionFitParams& p) {
  DiffusionFit f;
  const std::size_t L = c.t.size();
  if (L < 3) return f;
  std::vector<double> lt(L);
  for (std::size_t k = 0; k < L; ++k)
    lt[k] = std::log(c.t[k]);
  const auto identity = [](double v) { return v; };

  // The window: lags lo..hi (hi = L: none).
  std::size_t lo = L, hi = L;
  const bool given = std::isfinite(p.window_t0) && std::isfinite(p.window_t1);
  const double w1 = given ? p.window_t1 : c.run_time / 16;
  for (std::size_t k = 0; k < L; ++k)
    if (c.t[k] <= w1 * (1 + 1e-12)) hi = k;
  if (hi < L) {
    const double w0 = given ? p.window_t0 : c.t[hi] / 10;
    lo = hi;
    while (lo > 0 && c.t[lo - 1] >= w0 * (1 - 1e-12))
      --lo;
  }
  const bool window = hi < L && hi - lo + 1 >= 3;
  if (window) {
    f.t0 = c.t[lo];
    f.t1 = c.t[hi];
    const Fitted d = fit_with_blocks(c.t, c.d2, c.d2_error, c.d2_blocks, lo, hi, identity, false);
    f.D_window = d.slope.mean / 4;
    f.D_window_error = d.slope.error / 4;
    const Fitted s = fit_with_blocks(lt, c.d2, c.d2_error, c.d2_blocks, lo, hi, log_or_nan, true);
    f.slope = s.slope.mean;
    f.slope_error = s.slope.error;
    const double allowed =
        std::isfinite(f.slope_error) ? std::max(p.tolerance, 2 * f.slope_error) : p.tolerance;
    f.not_diffusive = !(std::abs(f.slope - 1) <= allowed);
    const Fitted x = fit_with_blocks(lt, c.d4, c.d4_error, c.d4_blocks, lo, hi, log_or_nan, true);
    f.d4 = {x.slope.mean,
            x.slope.error,
            std::exp(x.intercept.mean),
            std::exp(x.intercept.mean) * x.intercept.error,
            f.t0,
            f.t1};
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
    const std::size_t a = best_lo, b = best_lo + best_n; // lags a..b
    const Fitted q = fit_with_blocks(lt, c.d2, c.d2_error, c.d2_blocks, a, b, log_or_nan, true);
    const double A = std::exp(q.intercept.mean);
    f.subdiffusive = {q.slope.mean, q.slope.error, A, A * q.intercept.error, c.t[a], c.t[b]};
    if (!f.not_diffusive && f.D_window > 0 && f.subdiffusive.exponent < 1)
      f.t_cross = std::pow(A / (4 * f.D_window), 1 / (1 - f.subdiffusive.exponent));
    // The crossover fit, from the first lag in the lowest 3% of the dip within the fit range
    // (past the ballistic regime's influence; the noisy lags beyond the range play no part) to
    // the window's end.
    if (window) {
      double dip = 1;
      for (std::size_t k = first; k < hi; ++k)
        if (s[k] < dip) dip = s[k];
      std::size_t from = first;
      while (from < hi && !(s[from] <= dip + kCrossoverStart * (1 - dip)))
        ++from;
      if (from < hi)
        f.crossover = fit_crossover(c, lt, from, hi, f.D_window, f.subdiffusive.exponent);
    }
  }

  // The reported D (README, "The D fit": the crossover fit has the smaller bias).
  if (std::isfinite(f.crossover.D)) {
    f.D = f.crossover.D;
    f.D_error = f.crossover.D_error;
    f.method = "crossover";
  } else if (std::isfinite(f.D_window)) {
    f.D = f.D_window;
    f.D_error = f.D_window_error;
    f.method = "window";
  }
  return f;
}

} // namespace granudiff
