#pragma once
// The diffusion numbers of a mean-squared-displacement curve (src/observables/displacement.hpp),
// each with its standard error and its fit range. Derivations and the measured biases: README,
// "The D fit".
//
//  - Window [t0, t1]: displacement.fit_window, by default the decade [t1 / 10, t1] of lags, t1
//    the longest lag <= run / 16 (one block of origins, so that every block holds origins and a
//    window reaches at most into the next block); at least 3 lags, else the window's numbers are
//    NaN.
//  - D_window: weighted straight-line fit <d^2> = 4 D t + c over the window (weights
//    1 / error^2, gsl_fit_wlinear; the free intercept takes up a constant offset, -4 D / gamma
//    for free Langevin disks). 2D Einstein convention; D_seed = 4 D is the seed's (<d^2> ~ D t).
//  - slope: of ln <d^2> against ln t over the window; not_diffusive when
//    |slope - 1| > max(tolerance, 2 slope_error) (either side: still ballistic or still
//    subdiffusive), or when the slope is not measured. D_window is then biased either way: low
//    for a sharp crossover from t^eta, high for the additive A t^eta + 4 D t.
//  - Crossover fit over [t_start, t1]:
//    <d^2> = 4 D t (1 + (t_x / t)^beta)^((1 - eta) / beta), i.e. A t^eta (A = 4 D t_x^(1-eta))
//    at t << t_x and 4 D t at t >> t_x, beta the sharpness (beta = 1 - eta: the additive
//    A t^eta + 4 D t); t_start the first lag past the ballistic regime whose local slope is in
//    the lowest 3% of the dip below 1 within [.., t1], s <= s_min + 0.03 (1 - s_min) with s_min
//    the least local slope up to t1. Nonlinear least squares
//    on ln <d^2>, every lag weighted the same (gsl_multifit_nlinear, trust region, started at
//    beta = 0.5, 1, 2, 4, the least sum of squares kept). None (NaN) without a subdiffusive
//    stretch, with fewer than 6 lags, or when it fails or gives eta >= 1.
//  - D, the reported value: the crossover fit's where it is finite, else the window's
//    (method says which; the choice is measured in the README).
//  - x: of ln <d^4> against ln t over the window (2 in the diffusive regime).
//  - eta_2, A: <d^2> = A t^eta_2 over the subdiffusive stretch: the longest run of at least 3
//    consecutive lag intervals, after the local slope has first fallen below 1 (past the
//    ballistic regime), whose local slope s is clearly below 1, s + 2 sigma_s < 1 (sigma_s from
//    the two lags' relative errors in quadrature), and in the lower half of the dip,
//    s <= s_min + (1 - s_min) / 2 with s_min the least local slope past the ballistic regime
//    (the approach to diffusion from below is not part of the stretch). None: NaN.
//  - t_cross = (A / (4 D_window))^(1 / (1 - eta_2)), where A t^eta_2 meets 4 D t; NaN without a
//    stretch or when not_diffusive (D_window is then not the long-time D).
// Errors: each fit is repeated on the curve of each fit block (DiffusionCurves::d2_blocks) that
// has all the lags of its range (same weights); the error is sd(block results) / sqrt(K), K >= 2
// (NaN otherwise). This takes the correlations between lags into account, which the fits' own
// covariance would not.
#include <cmath>
#include <string>
#include <vector>

namespace granudiff {

// The fit keys of [displacement] (src/observables/displacement.cpp): the window of the D line
// and the diffusive tolerance.
struct DiffusionFitParams {
  double window_t0 = NAN, window_t1 = NAN; // the D window; NaN: the default decade
  double tolerance = 0.05;                 // on |slope - 1| for not_diffusive
};

struct DiffusionCurves {
  std::vector<double> t; // lag times
  std::vector<double> d2, d2_error, d4, d4_error;
  std::vector<std::vector<double>> d2_blocks, d4_blocks; // [fit block][lag], NaN where empty
  double run_time = 0;                                   // the production's length
};

struct PowerLaw {
  double exponent = NAN, exponent_error = NAN;
  double prefactor = NAN, prefactor_error = NAN;
  double t0 = NAN, t1 = NAN; // fit range
};

// <d^2> = 4 D t (1 + (t_x / t)^beta)^((1 - eta) / beta) over [t0, t1].
struct CrossoverFit {
  double D = NAN, D_error = NAN;
  double t_x = NAN, t_x_error = NAN;
  double eta = NAN, eta_error = NAN;
  double beta = NAN, beta_error = NAN;
  double t0 = NAN, t1 = NAN;
  double rms_log_residual = NAN; // of ln <d^2> about the fitted form
  static double model(double t, double D, double t_x, double eta, double beta);
};

struct DiffusionFit {
  double D = NAN, D_error = NAN; // <d^2> = 4 D t: the crossover fit's, else the window's
  std::string method;            // "crossover", "window", or "" (none)
  double D_window = NAN, D_window_error = NAN;
  double t0 = NAN, t1 = NAN; // the window
  double slope = NAN, slope_error = NAN;
  bool not_diffusive = true; // not diffusive in the window (see the header)
  CrossoverFit crossover;
  PowerLaw d4;           // x = d4.exponent
  PowerLaw subdiffusive; // eta_2 = exponent, A = prefactor
  double t_cross = NAN;
  double D_seed() const { return 4 * D; }
  double D_seed_error() const { return 4 * D_error; }
};

DiffusionFit fit_diffusion(const DiffusionCurves& c, const DiffusionFitParams& p = {});

} // namespace granudiff
