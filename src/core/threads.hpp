#pragma once
// The number of threads the dynamics runs on: OpenMP's, which OMP_NUM_THREADS decides (1 in a
// build without OpenMP). Recorded in every output file and printed in the run summary.
#ifdef _OPENMP
#include <omp.h>
#endif

namespace granudiff {

// Loops over fewer items than this run on the calling thread alone: waking a second thread costs
// microseconds per parallel region, more than a small loop (a two-disk scene would pay it every
// step). Serial and threaded loops give the same bits, so this changes speed only.
constexpr long kParallelMin = 256;

inline int thread_count() {
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}

} // namespace granudiff
