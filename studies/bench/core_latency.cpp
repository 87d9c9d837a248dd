// What data crossing between two cores costs on this machine, for the two-thread limit of the
// kernel (studies/bench/PROFILE.md, "Two threads: what crossing cores costs"):
//  - round_trip: one cache line passed back and forth between two threads pinned to the first
//    two CPUs of the process's affinity mask, median over 200000 passes (a barrier between
//    two threads costs at least one);
//  - omp_region: an empty `#pragma omp parallel` region on two threads, the median of 20000;
//  - team_parts: the same for the code's own team (src/core/thread_team.hpp: run_parts with two
//    empty parts), which replaced those regions in the threaded loops;
//  - omp_region_work, team_parts_work: the same with parts that each spin for 5 us, less those
//    5 us: what a hand-off adds to a loop's parts (with empty parts the caller's last fence
//    waits for its line's round trip, which a part of real work hides);
//  - stream_*: one thread reads an array of doubles that the other core has just written (the
//    forces or positions a per-disk pass leaves), in order ("stream") and in a random order of
//    its cache lines ("gather", what the pair loop does to a neighbour's coordinates), against
//    the same read of the array the reading core wrote itself; ns per cache line, median of 21.
// Sizes: 16 KiB to 2 MiB, the per-thread data of N = 2e3 to 2e5.
//
//   build/core_latency
#include "src/core/thread_team.hpp"

#include <omp.h>
#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <numeric>
#include <random>
#include <thread>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

void pin(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  pthread_setaffinity_np(pthread_self(), sizeof set, &set);
}

// Median ns of one round trip of a cache line between cpu a and cpu b.
double round_trip(int a, int b) {
  alignas(64) static std::atomic<long> flag{0};
  constexpr long passes = 200000, per_sample = 1000;
  flag = 0;
  std::thread partner([&] {
    pin(b);
    for (long i = 1; i <= passes; ++i) {
      while (flag.load(std::memory_order_acquire) != 2 * i - 1) {
      }
      flag.store(2 * i, std::memory_order_release);
    }
  });
  pin(a);
  std::vector<double> samples;
  for (long i = 1; i <= passes;) {
    const auto t0 = Clock::now();
    for (long k = 0; k < per_sample; ++k, ++i) {
      flag.store(2 * i - 1, std::memory_order_release);
      while (flag.load(std::memory_order_acquire) != 2 * i) {
      }
    }
    samples.push_back(std::chrono::duration<double, std::nano>(Clock::now() - t0).count() /
                      per_sample);
  }
  partner.join();
  return median(samples);
}

// Median ns of an empty two-thread OpenMP region; -1 when the team had fewer threads.
double omp_region() {
  std::vector<double> samples;
  int team = 0;
  for (int r = 0; r < 20000; ++r) {
    const auto t0 = Clock::now();
#pragma omp parallel num_threads(2)
    {
#pragma omp master
      team = omp_get_num_threads();
    }
    samples.push_back(std::chrono::duration<double, std::nano>(Clock::now() - t0).count());
  }
  return team == 2 ? median(samples) : -1;
}

// Spins for `ns` nanoseconds (0: returns at once).
void busy(double ns) {
  if (ns <= 0) return;
  const auto t0 = Clock::now();
  while (std::chrono::duration<double, std::nano>(Clock::now() - t0).count() < ns) {
  }
}

// Median ns of run_parts(2, parts of `work` ns each) on the code's team, less `work`.
double team_parts(double work) {
  std::vector<double> samples;
  auto part = [work](int) { busy(work); };
  for (int r = 0; r < 20000; ++r) {
    const auto t0 = Clock::now();
    granudiff::run_parts(2, part);
    samples.push_back(std::chrono::duration<double, std::nano>(Clock::now() - t0).count());
  }
  return median(samples) - work;
}

// The same for a two-thread OpenMP region.
double omp_region_work(double work) {
  std::vector<double> samples;
  for (int r = 0; r < 20000; ++r) {
    const auto t0 = Clock::now();
#pragma omp parallel num_threads(2)
    busy(work);
    samples.push_back(std::chrono::duration<double, std::nano>(Clock::now() - t0).count());
  }
  return median(samples) - work;
}

// ns per cache line for cpu `reader` to read `lines` lines in `order`, after cpu `writer` wrote
// them (writer == reader: the reader's own data), median of 21 rounds.
double read_after_write(int writer, int reader, const std::vector<int>& order) {
  const std::size_t lines = order.size();
  std::vector<double> data(lines * 8, 1.0);
  std::atomic<int> turn{0};
  constexpr int rounds = 21;
  const bool other = writer != reader;
  std::thread writer_thread;
  auto write = [&] {
    for (double& d : data)
      d += 1.0;
  };
  if (other)
    writer_thread = std::thread([&] {
      pin(writer);
      for (int r = 0; r < rounds; ++r) {
        while (turn.load() != 2 * r) {
        }
        write();
        turn.store(2 * r + 1);
      }
    });
  pin(reader);
  std::vector<double> samples;
  double sink = 0;
  for (int r = 0; r < rounds; ++r) {
    if (other) {
      while (turn.load() != 2 * r + 1) {
      }
    } else {
      write();
    }
    const auto t0 = Clock::now();
    double s[4] = {0, 0, 0, 0}; // independent sums: the loads overlap as far as the core allows
    for (std::size_t k = 0; k < lines; ++k)
      s[k % 4] += data[8 * std::size_t(order[k])];
    samples.push_back(std::chrono::duration<double, std::nano>(Clock::now() - t0).count() /
                      double(lines));
    sink += s[0] + s[1] + s[2] + s[3];
    if (other) turn.store(2 * r + 2);
  }
  if (other) writer_thread.join();
  if (sink < 0) std::printf("%g\n", sink);
  return median(samples);
}

} // namespace

int main() {
  cpu_set_t mask;
  sched_getaffinity(0, sizeof mask, &mask);
  std::vector<int> cpus;
  for (int c = 0; c < CPU_SETSIZE; ++c)
    if (CPU_ISSET(c, &mask)) cpus.push_back(c);
  if (cpus.size() < 2) {
    std::fprintf(stderr, "core_latency: the process may run on %zu CPU: needs 2\n", cpus.size());
    return 2;
  }
  const int a = cpus[0], b = cpus[1];
  std::printf("measure,bytes,ns\n");
  std::printf("omp_region,0,%.1f\n", omp_region()); // first: its team is not pinned
  std::printf("team_parts,0,%.1f\n", team_parts(0));
  std::printf("omp_region_work,0,%.1f\n", omp_region_work(5000));
  std::printf("team_parts_work,0,%.1f\n", team_parts(5000));
  std::printf("round_trip,64,%.1f\n", round_trip(a, b));
  std::mt19937 rng(1);
  for (long bytes : {16L << 10, 128L << 10, 512L << 10, 2L << 20}) {
    std::vector<int> order(bytes / 64);
    std::iota(order.begin(), order.end(), 0);
    std::printf("stream_other_core,%ld,%.2f\n", bytes, read_after_write(b, a, order));
    std::printf("stream_own_core,%ld,%.2f\n", bytes, read_after_write(a, a, order));
    std::shuffle(order.begin(), order.end(), rng);
    std::printf("gather_other_core,%ld,%.2f\n", bytes, read_after_write(b, a, order));
    std::printf("gather_own_core,%ld,%.2f\n", bytes, read_after_write(a, a, order));
  }
  return 0;
}
