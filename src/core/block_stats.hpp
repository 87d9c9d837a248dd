#pragma once
// Means with standard errors, the one implementation used by every stage and observer.
#include <cmath>
#include <cstddef>
#include <vector>

namespace granudiff {

struct MeanError {
  double mean = NAN;
  double error = NAN; // standard error of the mean; NAN when it cannot be estimated
};

// Mean and standard error of independent values: sd / sqrt(K).
inline MeanError mean_error(const std::vector<double>& x) {
  MeanError out;
  if (x.empty()) return out;
  const double k = static_cast<double>(x.size());
  double mean = 0;
  for (double v : x)
    mean += v;
  mean /= k;
  out.mean = mean;
  if (x.size() < 2) return out;
  double var = 0;
  for (double v : x)
    var += (v - mean) * (v - mean);
  out.error = std::sqrt(var / (k - 1) / k);
  return out;
}

// Mean of time-correlated samples, with the standard error from `blocks` block averages (the
// samples beyond a whole number of blocks enter the mean only).
inline MeanError block_mean(const std::vector<double>& x, std::size_t blocks = 10) {
  MeanError out = mean_error(x);
  const std::size_t size = x.size() / blocks;
  if (size == 0) {
    out.error = NAN;
    return out;
  }
  std::vector<double> means(blocks, 0.0);
  for (std::size_t b = 0; b < blocks; ++b) {
    for (std::size_t k = 0; k < size; ++k)
      means[b] += x[b * size + k];
    means[b] /= size;
  }
  double var = 0;
  for (double m : means)
    var += (m - out.mean) * (m - out.mean);
  out.error = std::sqrt(var / (blocks * (blocks - 1.0)));
  return out;
}

} // namespace granudiff
