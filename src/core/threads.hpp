#pragma once
// The number of threads the dynamics runs on, chosen once per process before the run starts
// (choose_threads, README "Threads") and recorded in every output file (root attributes
// `threads`, `threads_reason`) and the run summary. 1 in a build without OpenMP.
#include "src/core/thread_team.hpp"

#include <atomic>
#include <string>

namespace granudiff {

// Loops over fewer items than this run on the calling thread alone: handing parts to the team
// costs a fraction of a microsecond (src/core/thread_team.hpp), more than a small loop (a
// two-disk scene would pay it every step). Serial and threaded loops give the same bits, so this
// changes speed only.
constexpr long kParallelMin = 256;

// True when a loop over n items runs on several threads: n >= kParallelMin and more than one
// thread chosen. A loop for which it is false runs on the calling thread without the team.
bool runs_threaded(long n);

// The threads every later threaded loop runs on (use_threads; the OpenMP default before).
int thread_count();

// body(part) for part = 0, ..., parts - 1: part k on team thread k when parts > 1 (part 0 on
// the calling thread; src/core/thread_team.hpp), else on the calling thread (parts:
// thread_count() or 1, from runs_threaded).
template <class Body> inline void for_each_part(int parts, Body&& body) {
  if (parts > 1) {
    run_parts(parts, body);
  } else {
    body(0);
  }
}

// for (i = 0; i < n; ++i) body(i), on the chosen threads (thread t the t-th of thread_count()
// equal contiguous shares) when runs_threaded(n), else on the calling thread. Each body(i) must
// be independent of the others, so both give the same bits.
template <class Index, class Body> inline void parallel_for(Index n, Body&& body) {
  // Each part calls its own copy of the body, whose address nothing else sees: the compiler can
  // then keep what it captured in registers (a store through a captured pointer cannot alias
  // it) and vectorise; through the shared body it reloads them every time.
  const int parts = runs_threaded(static_cast<long>(n)) ? thread_count() : 1;
  for_each_part(parts, [&](int part) {
    auto local = body;
    const Index first = static_cast<Index>(static_cast<long>(n) * part / parts);
    const Index last = static_cast<Index>(static_cast<long>(n) * (part + 1) / parts);
    for (Index i = first; i < last; ++i)
      local(i);
  });
}

// body(task, part) for task = 0, ..., tasks - 1 in any order, each task once, on the chosen
// threads when `threaded` and tasks > 1 (each thread takes the next task when it has finished
// one: tasks of unequal cost), else in order on the calling thread with part 0. part <
// thread_count() names the thread, for per-thread scratch. Tasks must be independent.
template <class Body> inline void for_each_task(long tasks, bool threaded, Body&& body) {
  if (!threaded || tasks <= 1 || thread_count() <= 1) {
    for (long task = 0; task < tasks; ++task)
      body(task, 0);
    return;
  }
  std::atomic<long> next{0};
  for_each_part(thread_count(), [&](int part) {
    for (long task; (task = next.fetch_add(1, std::memory_order_relaxed)) < tasks;)
      body(task, part);
  });
}

// Below this many disks `auto` takes one thread: a step is then too short for the barriers of
// a threaded step to pay (measured: README "Threads").
constexpr long kThreadedMinDisks = 100000;

struct ThreadChoice {
  int threads = 1;
  std::string reason; // how it was chosen, e.g. "--threads 2" or "auto: 2000 disks < 100000"
};

// requested > 0: that many (--threads). Otherwise OMP_NUM_THREADS when it is set; otherwise
// `auto`: one thread below kThreadedMinDisks disks, else the cores the process may run on
// (its affinity mask) less the other tasks running at the start (/proc/stat procs_running), at
// least one, so that two runs side by side or a shared node are not oversubscribed.
ThreadChoice choose_threads(int requested, long disks);

// Makes `choice` the thread count of every later parallel loop and of thread_count().
void use_threads(const ThreadChoice& choice);

const std::string& thread_reason();

} // namespace granudiff
