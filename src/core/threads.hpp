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

// Below this many disks `auto` takes one thread: a step is then too short for the barriers of
// a threaded step to pay (measured: README "Threads").
constexpr long kThreadedMinDisks = 50000;

struct ThreadChoice {
  int threads = 1;
  std::string reason; // how it was chosen, e.g. "--threads 2" or "auto: 2000 disks < 50000"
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
