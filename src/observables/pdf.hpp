#pragma once
// Displacement-distribution observer (group /pdf): P(d_x, t) and P(d_y, t) of single-disk
// displacements relative to the centre of mass, d_i = r_i(t0 + L) - r_i(t0) - (R(t0 + L) - R(t0))
// with R the mean (unwrapped) position of all disks (equal masses), at the lags L of pdf.lags.
//
// Sampling: production is sampled every E = pdf.every steps, at first + j E (relative to the
// production start, so every lag, a multiple of E, ends on a sample).
// Lags: pdf.lags, by default the half-decade points of the /displacement lag grid (so that the
// two can be compared lag by lag), independent of run.steps; a lag the run does not reach is
// listed in lags_not_reached and has no histogram.
// Time origins (exact, bounded memory): lag L takes origins t0 = first + m S_L with the spacing
// S_L = E max(1, floor(L / (E K))), K = 32 origins per lag window; it keeps
// the snapshots of its origins that are still open (t0 in (t - L, t]), a ring of at most 2K + 1
// snapshots of N positions: memory at most (2K + 1) x 2N doubles per lag, whatever the run length
// (15 lags of N = 4000: 32 MB). Short lags (L <= K E) use every sample as an origin. Each
// displacement is taken over exactly L steps; origins closer than L overlap, as in any
// time-origin average. The snapshot of a closed origin is reused for the next one opened (a
// sample allocates nothing), and the lags closing an origin at a sample share the threads.
// Bins: fixed for each lag once its first origin closes, in units of sigma_L, the rms of the 2N
// components d_x, d_y of that first origin: edges +-sigma_L u_k, u_k = A sinh(k h), k = 0 .. M,
// M = 60, h = 0.075, A = 0.05 / h (u_1 = 0.05, u_60 = 30): 120 bins, 0.05 sigma wide at the centre
// and growing away from 0, reaching 30 sigma (a Gaussian falls to density 1e-5 / sigma at 4.6
// sigma, an exponential of the same variance at 14 sigma). Values beyond the edges are counted in
// outside_x, outside_y. (sigma_L = 0, nothing moved: sigma_L = 1.)
// Normalisation: x = counts_x / (samples w), with samples = origins x N the number of values of
// each component and w the bin width: unit area when nothing fell outside.
// Isotropy: per lag, max over the bins with counts of |P_x - P_y| / (its Poisson error) =
// |counts_x - counts_y| / sqrt(counts_x + counts_y); about 3 for isotropic independent samples
// over 120 bins. Overlapping origins correlate the counts (the Poisson error then understates
// the noise), so larger values are not by themselves anisotropy: a guide, not a test statistic.
// Moments: <d_x^2>, <d_y^2>, <d_x^4>, <d_y^4> of the same displacements, exact (summed, not
// binned), for the collapse of Eq. pdf1 and the kurtosis.
// Output: lag_steps [L], lag_time [L] (L dt), origins [L], samples [L], scale [L] (sigma_L),
// bin_edges [L, 121], x, y [L, 120], counts_x, counts_y [L, 120], outside_x, outside_y [L],
// isotropy [L], d2x, d2y, d4x, d4y [L], lags_not_reached; attributes every, origins_per_window (K),
// isotropy_max (over lags).
#include "src/observables/displacement.hpp"
#include "src/observables/observer.hpp"

#include <deque>

namespace granudiff {

// [pdf]: P(d_x, t), P(d_y, t) of single-disk displacements relative to the centre of mass.
struct PdfParams {
  std::int64_t every = 0;         // sampling interval in steps (0: no /pdf)
  std::vector<std::int64_t> lags; // lag steps, increasing positive multiples of every
};

// Reads [pdf] (keys declared in pdf.cpp): its defaults depend on [displacement] and
// run.check_every; defaults are recorded. InputError naming the key otherwise.
PdfParams read_pdf(Reader& in, const DisplacementParams& displacement, std::int64_t check_every);

class PdfObserver final : public Observer {
public:
  explicit PdfObserver(const PdfParams& params);
  std::string name() const override { return "pdf"; }
  bool lags_in_time() const override { return true; }
  bool wants(std::int64_t step) const override;
  void begin(const ObserverInfo& info, const io::Group* group) override;
  void observe(const Sample& sample) override;
  void save(Archive& out) const override;
  void load(const Archive& in) override;
  void write(const io::Group& group) const override;

  static constexpr int kOrigins = 32; // origins per lag window
  static constexpr int kHalfBins = 60;
  static constexpr int kMoments = 4;       // <d_x^2>, <d_y^2>, <d_x^4>, <d_y^4>
  static std::vector<double> unit_edges(); // the 2M + 1 edges for sigma = 1
  // The bin b of u in [e[0], e[2M]) among unit_edges() e: e[b] <= u < e[b + 1], exactly as
  // std::upper_bound finds it (a table of the bins of a uniform grid, corrected by the edges).
  static int unit_bin(double u);

private:
  struct Lag {
    std::int64_t steps = 0, spacing = 0;
    std::deque<std::pair<std::int64_t, Eigen::Array2Xd>> ring; // open origins (step, positions)
    double scale = 0;                                          // sigma_L; 0 until set
    std::vector<std::int64_t> counts_x, counts_y;
    std::int64_t outside_x = 0, outside_y = 0, origins = 0;
    double moments[kMoments] = {}; // sums over origins of the disk means
  };
  void accumulate(Lag& lag, const Eigen::Array2Xd& d);

  std::int64_t every_;
  std::vector<Lag> lags_;
  std::int64_t first_ = 0, last_ = 0;
  double dt_ = 0;
  int n_ = 0;
  // observe()'s scratch, kept so that a sample allocates nothing: the lags closing an origin,
  // a displacement per thread, the snapshots of closed origins for the next ones opened.
  std::vector<std::size_t> closing_;
  std::vector<Eigen::Array2Xd> scratch_;
  std::vector<Eigen::Array2Xd> spare_;
};

} // namespace granudiff
