#include "src/core/threads.hpp"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <string>
#ifdef _OPENMP
#include <omp.h>
#endif

namespace granudiff {
namespace {

std::string chosen_reason = "OpenMP default";
int chosen_threads = 0; // 0: none chosen yet (thread_count: the OpenMP default)

// Tasks in the running state now, this process's own included (0 when unknown).
int running_tasks() {
  std::ifstream stat("/proc/stat");
  std::string key;
  long value = 0;
  while (stat >> key) {
    if (key == "procs_running" && stat >> value) return static_cast<int>(value);
    stat.ignore(1 << 16, '\n');
  }
  return 0;
}

} // namespace

ThreadChoice choose_threads(int requested, long disks) {
  if (requested > 0) return {requested, "--threads " + std::to_string(requested)};
#ifdef _OPENMP
  if (const char* env = std::getenv("OMP_NUM_THREADS"); env && *env)
    return {omp_get_max_threads(), std::string("OMP_NUM_THREADS=") + env};
  if (disks < kThreadedMinDisks)
    return {1, "auto: " + std::to_string(disks) + " disks < " + std::to_string(kThreadedMinDisks)};
  const int cores = affinity_cpus();
  const int others = std::max(0, running_tasks() - 1);
  const int free = std::clamp(cores - others, 1, cores);
  return {free, "auto: " + std::to_string(free) + " of " + std::to_string(cores) + " cores free (" +
                    std::to_string(others) + " other tasks running)"};
#else
  (void)disks;
  return {1, "a build without OpenMP"};
#endif
}

void use_threads(const ThreadChoice& choice) {
#ifdef _OPENMP
  chosen_threads = std::max(1, choice.threads);
#endif
  chosen_reason = choice.reason;
}

bool runs_threaded(long n) {
  return n >= kParallelMin && thread_count() > 1;
}

int thread_count() {
#ifdef _OPENMP
  return chosen_threads > 0 ? chosen_threads : omp_get_max_threads();
#else
  return 1;
#endif
}

const std::string& thread_reason() {
  return chosen_reason;
}

} // namespace granudiff
