#pragma once
// The number of threads the dynamics runs on: OpenMP's, which OMP_NUM_THREADS decides (1 in a
// build without OpenMP). Recorded in every output file and printed in the run summary.
#ifdef _OPENMP
#include <omp.h>
#endif

namespace granudiff {

inline int thread_count() {
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}

} // namespace granudiff
