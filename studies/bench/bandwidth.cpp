// The memory bandwidth of this machine, for the limit of the kernel at large N (README
// "Performance", studies/bench/PROFILE.md "The limit"): STREAM's four loops (copy a = b, scale
// a = s b, add a = b + c, triad a = b + s c) over arrays far larger than the caches, on the
// OpenMP threads of the run (OMP_NUM_THREADS), best of 10 passes each. Bytes counted as STREAM
// does: 16 per element for copy and scale, 24 for add and triad (a store's write-allocate read
// not counted).
//
//   build/bandwidth [MiB per array, default 512]
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace {

template <class Kernel> double best_seconds(Kernel&& kernel) {
  double best = 1e300;
  for (int pass = 0; pass < 10; ++pass) {
    const auto t0 = std::chrono::steady_clock::now();
    kernel();
    const std::chrono::duration<double> dt = std::chrono::steady_clock::now() - t0;
    best = std::min(best, dt.count());
  }
  return best;
}

} // namespace

int main(int argc, char** argv) {
  const long mib = argc > 1 ? std::atol(argv[1]) : 512;
  if (mib < 64) {
    std::fprintf(stderr, "bandwidth: MiB per array = %ld: must be >= 64 (above the caches)\n", mib);
    return 2;
  }
  const long n = mib * (1L << 20) / long(sizeof(double));
  std::vector<double> a(n), b(n), c(n);
#pragma omp parallel for schedule(static)
  for (long k = 0; k < n; ++k)
    a[k] = 1.0, b[k] = 2.0, c[k] = 0.5; // first touch by the thread that streams the range
  const double s = 3.0;
  double* pa = a.data();
  const double* pb = b.data();
  const double* pc = c.data();
  struct Row {
    const char* name;
    double bytes_per_element, seconds;
  };
  const Row rows[] = {
      {"copy", 16, best_seconds([&] {
#pragma omp parallel for simd schedule(static)
         for (long k = 0; k < n; ++k)
           pa[k] = pb[k];
       })},
      {"scale", 16, best_seconds([&] {
#pragma omp parallel for simd schedule(static)
         for (long k = 0; k < n; ++k)
           pa[k] = s * pb[k];
       })},
      {"add", 24, best_seconds([&] {
#pragma omp parallel for simd schedule(static)
         for (long k = 0; k < n; ++k)
           pa[k] = pb[k] + pc[k];
       })},
      {"triad", 24, best_seconds([&] {
#pragma omp parallel for simd schedule(static)
         for (long k = 0; k < n; ++k)
           pa[k] = pb[k] + s * pc[k];
       })},
  };
  std::printf("kernel,threads,mib_per_array,gb_per_s\n");
  for (const Row& r : rows)
    std::printf("%s,%d,%ld,%.2f\n", r.name, omp_get_max_threads(), mib,
                r.bytes_per_element * double(n) / r.seconds / 1e9);
  return a[n / 2] > 0 ? 0 : 1; // keeps the stores observable
}
