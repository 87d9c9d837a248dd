#pragma once
// The diffusion numbers of a mean-squared-displacement curve (src/observables/displacement.hpp),
// each with its standard error and its fit range [t0, t1].
//
//  - Long-time range: the decade [t1 / 10, t1] of lags, t1 the longest lag <= run / 16 (one
//    block of origins, so that every block holds origins and a window reaches at most into the
//    next block); at least 3 lags, else everything is NaN.
//  - D: weighted straight-line fit <d^2> = 4 D t + c over that range (weights 1 / error^2,
//    gsl_fit_wlinear; the free intercept takes up the ballistic offset, -4 D / gamma for free
//    Langevin disks). 2D Einstein convention; D_seed = 4 D is the seed's (<d^2> ~ D t).
//  - slope: of ln <d^2> against ln t over the same range; D is an upper bound (slope_below_one)
//    when slope + 2 slope_error < 1 (the curve is still subdiffusive there).
//  - x: of ln <d^4> against ln t over the same range (2 in the diffusive regime).
//  - eta_2, A: <d^2> = A t^eta_2 over the subdiffusive stretch: the longest run of at least 3
//    consecutive lag intervals, after the local slope has first fallen below 1 (past the
//    ballistic regime), whose local slope s is clearly below 1, s + 2 sigma_s < 1 (sigma_s from
//    the two lags' relative errors in quadrature), and in the lower half of the dip,
//    s <= s_min + (1 - s_min) / 2 with s_min the least local slope past the ballistic regime
//    (the approach to diffusion from below is not part of the stretch). None: NaN.
//  - t_cross = (A / (4 D))^(1 / (1 - eta_2)), where A t^eta_2 meets 4 D t (NaN without a stretch).
// Errors: each fit is repeated on the curve of each of 8 fit blocks (2 adjacent blocks of
// origins each, twice the longest lag of the long-time range, so that neighbouring fit blocks
// share at most half a window) that has all the lags of its range (same weights); the error is
// sd(block results) / sqrt(K), K >= 2 (NaN otherwise). This takes the correlations between
// lags into account, which the fits' own covariance would not; the residual overlap of
// neighbouring fit blocks still makes it somewhat small.
#include <cmath>
#include <string>
#include <vector>

namespace granudiff {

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

struct DiffusionFit {
  double D = NAN, D_error = NAN; // <d^2> = 4 D t
  double t0 = NAN, t1 = NAN;     // the long-time range
  double slope = NAN, slope_error = NAN;
  bool slope_below_one = false; // D is an upper bound
  PowerLaw d4;                  // x = d4.exponent
  PowerLaw subdiffusive;        // eta_2 = exponent, A = prefactor
  double t_cross = NAN;
  double D_seed() const { return 4 * D; }
  double D_seed_error() const { return 4 * D_error; }
};

DiffusionFit fit_diffusion(const DiffusionCurves& c);

} // namespace granudiff
