#pragma once
// The process's team of worker threads, which runs the parts of every threaded loop
// (src/core/threads.hpp: parallel_for, for_each_part, for_each_task). It replaces OpenMP's
// parallel regions there: libgomp starts and ends every region with a futex system call, 2.4 to
// 4.0 us a two-thread region in this virtual machine against 0.3 to 1.2 us for the team's
// hand-off through one cache line each way (build/core_latency; studies/bench/PROFILE.md,
// "Round sixteen"), and a verlet step has three.
//
// The workers wait for the next part spinning (with `pause`) for kSpinMicroseconds, then asleep
// on a futex (raw system calls, thread_team.cpp): a run that hands off parts every few
// microseconds never enters the kernel, and a team left idle (a serial phase, an output) stops
// using its cores within that time. A wake-up system call is made only when a thread sleeps.
#include <memory>

namespace granudiff {

// How long an idle worker spins before it sleeps.
constexpr int kSpinMicroseconds = 200;

// The CPUs of this process's affinity mask, at least 1.
int affinity_cpus();

namespace detail {
using PartCall = void (*)(void* body, int part);
// call(body, part) for part = 0, ..., parts - 1, all at once: part 0 on the calling thread,
// part k on worker k; returns when every part has returned (an exception of part 0 is rethrown
// then; one of a worker's part ends the process, as in an OpenMP region). The team holds
// exactly parts - 1 workers, created or replaced on the first call with another count. A call
// from inside a part runs its parts one after the other on that thread. The team is the
// process's: calls from two threads outside it must not overlap (the run's thread makes them).
void run_team_parts(int parts, PartCall call, void* body);
} // namespace detail

// body(part) for part = 0, ..., parts - 1 at once, part k on team thread k (part 0: the caller).
template <class Body> inline void run_parts(int parts, Body& body) {
  detail::run_team_parts(
      parts, [](void* b, int part) { (*static_cast<Body*>(b))(part); },
      const_cast<void*>(static_cast<const void*>(std::addressof(body))));
}

} // namespace granudiff
