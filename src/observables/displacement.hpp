#pragma once
// Displacement observer (group /displacement): moments of the displacements of the disks over
// lags on a logarithmic grid, exact for every lag it reports, and the diffusion numbers fitted
// to them (src/observables/diffusion_fit.hpp).
//
// Sampling: the unwrapped positions (State::position) every `displacement.every` steps of
// production, sample j at step first + j * every (j = 0 is the production's first state).
//
// Correlator (multiple resolution, exact): level k keeps, in a ring of 100 slots, the positions
// of the last 100 samples whose index is a multiple of 10^k (the positions themselves, never
// averaged). Lags, in samples: round(10^(i / points_per_decade)), i = 0, 1, ...; a lag below 100
// is served by level 0, a lag in [10^(k+1), 10^(k+2)) by level k, rounded to the nearest
// multiple of 10^k (at most 5 % off the grid; duplicates dropped). Lag l of level k averages over
// every origin o that is a multiple of 10^k with o + l a sample: floor((J - 1 - l) / 10^k) + 1
// of them after J samples. Memory: levels x 100 positions per disk; cost per sample: the lags of
// level 0 plus a tenth of those of level 1, and so on, each one pass over the disks without
// temporaries; the lags of a sample share the threads (each lag's sums its own, so the bits do
// not depend on the thread count).
// Length-independent: a lag joins the grid when the first sample reaches it and a level is
// opened when the first sample reaches 10^k (seeded with sample 0 from the level below), so the
// state after J samples is the same whatever length the run was asked for: a run continued to a
// longer length is bit for bit the run asked for at that length (README "Extending a run").
//
// Moments per lag, over disks and origins: <d_x^2>, <d_y^2>, <d^2>, <d^4>, <d^6> with d the
// displacement relative to the centre of mass, d_i = [r_i(o + l) - r_i(o)] - (1/N) sum_j [r_j(o
// + l) - r_j(o)] (the mean over all disks, whatever the species); the raw moments <d^2>_raw,
// <d^4>_raw without that removal beside them. The non-Gaussian parameter in its 2D form,
// alpha_2 = <d^4> / (2 <d^2>^2) - 1 (zero for a Gaussian in two dimensions). For all disks and
// per species: small = the first N/2 disks, large = the rest.
//
// Errors: the origins are split by time into blocks of B samples, B the least power of 2 that
// keeps them at most 32 (B doubles and neighbouring blocks merge when the samples outgrow 32 B,
// so 16 to 32 blocks hold origins once the run has 32 samples); a moment's standard error is
// sd(block means) / sqrt(K) over the K blocks that hold origins of that lag (NaN if K < 2).
// Blocks are independent only while the lag is short against a block (1/32 to 1/16 of the run);
// at longer lags neighbouring blocks share stretches of trajectory and the error is
// underestimated. The block means of <d^2> and <d^4> are written (/displacement/blocks) so that
// a refit offline has the same errors.
//
// Units: lag_time in the time unit of the scene (lag_steps x integrator.dt), moments in powers
// of the length unit. D follows the 2D Einstein convention <d^2> = 4 D t; D_seed = 4 D is the
// seed's (<d^2> ~ D t, its Eq. x2t).
#include "src/observables/diffusion_fit.hpp"
#include "src/observables/observer.hpp"

#include <array>

namespace granudiff {

class DisplacementCorrelator {
public:
  enum Group { all, small, large, groups };
  enum Moment { dx2, dy2, d2, d4, d6, d2_raw, d4_raw, moments };
  static constexpr int kCapacity = 100; // ring slots per level
  static constexpr int kBlocks = 32;    // at most; 16 to 32 hold origins (see the header)

  DisplacementCorrelator() = default;
  DisplacementCorrelator(int n, int points_per_decade);

  // The lag grid in samples up to max_lag (see the header).
  static std::vector<std::int64_t> lag_grid(std::int64_t max_lag, int points_per_decade);

  void add(const Eigen::Array2Xd& position); // the next sample

  std::int64_t samples() const { return samples_; }
  int disks() const { return n_; }
  const std::vector<std::int64_t>& lags() const { return lags_; }
  std::int64_t origins(std::size_t lag) const;
  std::int64_t origins(std::size_t lag, int block) const { return counts_[lag * kBlocks + block]; }
  double mean(std::size_t lag, int group, int moment) const;
  double error(std::size_t lag, int group, int moment) const;
  double block_mean(std::size_t lag, int block, int group, int moment) const; // NaN if empty
  std::int64_t block_samples() const { return block_; } // B: origins [b B, (b + 1) B) in block b

  void save(Archive& out) const;
  void load(const Archive& in);

private:
  std::size_t at(std::size_t lag, int block, int group, int moment) const {
    return ((lag * kBlocks + block) * groups + group) * moments + moment;
  }
  void grow(std::int64_t j); // the levels and lags that sample j reaches; blocks merged for it
  void add_lag(std::int64_t lag);

  int n_ = 0, ppd_ = 8;
  std::int64_t block_ = 1, samples_ = 0;
  int next_grid_ = 0; // index of the next grid point not yet a lag
  std::vector<std::int64_t> lags_;
  std::vector<std::vector<std::size_t>> level_lags_; // lag indices served by each level
  std::vector<Eigen::ArrayXXd> ring_;                // per level: 2 x (n * kCapacity)
  std::vector<double> sums_;                         // of per-origin disk means
  std::vector<std::int64_t> counts_;                 // origins per lag and block
  struct Due {
    std::size_t level, lag;
  };
  std::vector<Due> due_; // add()'s lags of the sample (scratch, kept to avoid reallocating)
};

class Reader;

// [displacement]: how often positions are sampled, how dense the lag grid is, and the D fit.
struct DisplacementParams {
  std::int64_t every = 100;  // displacement.every: sampling interval in steps (0: no observer)
  int points_per_decade = 8; // displacement.points_per_decade: lags per decade, 1 to 20
  // displacement.fit_window = [t0, t1] (0 < t0 < t1, time units; [] or absent: the decade
  // ending at the longest lag <= run / 16) and displacement.diffusive_tolerance (0 to 1).
  DiffusionFitParams fit;
};

// Reads [displacement] (its keys are declared in displacement.cpp; read for every command, so
// packing and jam files record them too); displacement.every defaults to run.check_every.
DisplacementParams read_displacement(Reader& in, std::int64_t check_every);

class DisplacementObserver final : public Observer {
public:
  explicit DisplacementObserver(DisplacementParams p) : params_(p) {}
  std::string name() const override { return "displacement"; }
  bool lags_in_time() const override { return true; }
  bool wants(std::int64_t step) const override;
  void begin(const ObserverInfo& info, const io::Group* group) override;
  void observe(const Sample& sample) override;
  void save(Archive& out) const override;
  void load(const Archive& in) override;
  void write(const io::Group& group) const override;

  const DisplacementCorrelator& correlator() const { return c_; }
  DiffusionCurves curves() const; // <d^2>, <d^4> of all disks with their block curves
  DiffusionFit fit() const { return fit_diffusion(curves(), params_.fit); }
  void summary(ObserverSummary& into) const override { into.diffusion = fit(); }

private:
  DisplacementParams params_;
  std::int64_t first_ = 0, last_ = 0;
  double dt_ = 0;
  bool started_ = false; // the correlator is built (by begin or by load)
  DisplacementCorrelator c_;
};

} // namespace granudiff
