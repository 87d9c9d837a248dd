#pragma once
// The number of threads the dynamics runs on, chosen once per process before the run starts
// (choose_threads, README "Threads") and recorded in every output file (root attributes
// `threads`, `threads_reason`) and the run summary. 1 in a build without OpenMP.
#include <string>

namespace granudiff {

// Loops over fewer items than this run on the calling thread alone: waking a second thread costs
// microseconds per parallel region, more than a small loop (a two-disk scene would pay it every
// step). Serial and threaded loops give the same bits, so this changes speed only.
constexpr long kParallelMin = 256;

// True when a loop over n items runs on several threads: n >= kParallelMin and more than one
// thread chosen. A loop for which it is false must not enter an OpenMP region at all: libgomp
// ends every parallel region with a futex wake, a system call, even for a team of one thread or
// under a false `if` clause (5 a verlet step, 9% of one thread's time at N = 2000 in a virtual
// machine; studies/bench/PROFILE.md, "Round six").
bool runs_threaded(long n);

// for (i = 0; i < n; ++i) body(i), on the chosen threads (static schedule) when
// runs_threaded(n), else on the calling thread without entering OpenMP. Each body(i) must be
// independent of the others, so both give the same bits.
template <class Index, class Body> inline void parallel_for(Index n, Body&& body) {
  // Each branch calls its own copy of the body (one per thread), whose address nothing else
  // sees: the compiler can then keep what it captured in registers (a store through a captured
  // pointer cannot alias it) and vectorise; through the shared body it reloads them every time.
  if (runs_threaded(n)) {
#pragma omp parallel
    {
      auto local = body;
#pragma omp for schedule(static)
      for (Index i = 0; i < n; ++i)
        local(i);
    }
  } else {
    auto local = body;
    for (Index i = 0; i < n; ++i)
      local(i);
  }
}

// body(part) for part = 0, ..., parts - 1: part k on thread k when parts > 1 (schedule(static,
// 1); a smaller team than asked for takes several parts), else on the calling thread without
// entering OpenMP (parts: thread_count() or 1, from runs_threaded).
template <class Body> inline void for_each_part(int parts, Body&& body) {
  if (parts > 1) {
#pragma omp parallel for schedule(static, 1) num_threads(parts)
    for (int part = 0; part < parts; ++part)
      body(part);
  } else {
    body(0);
  }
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

int thread_count();
const std::string& thread_reason();

} // namespace granudiff
