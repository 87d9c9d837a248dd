#include "src/core/thread_team.hpp"

#include <linux/futex.h>
#include <sched.h>
#include <strings.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <climits>
#include <cstdlib>
#include <exception>
#include <memory>
#include <thread>
#include <vector>

namespace granudiff {
namespace {

using Clock = std::chrono::steady_clock;

inline void cpu_pause() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

// The CPUs of this process's affinity mask (at least 1).
std::size_t usable_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) != 0) return 1;
  return static_cast<std::size_t>(std::max(1, CPU_COUNT(&set)));
}

// Linux futexes on an atomic int: sleep while it holds `expected`; wake every sleeper. Raw
// system calls, not std::atomic::wait, whose libstdc++ form calls sched_yield before it sleeps,
// which on a loaded machine hands the CPU to another process for a whole time slice.
static_assert(sizeof(std::atomic<int>) == sizeof(int) && std::atomic<int>::is_always_lock_free);
void futex_wait(const std::atomic<int>& word, int expected) {
  syscall(SYS_futex, reinterpret_cast<const int*>(&word), FUTEX_WAIT_PRIVATE, expected, nullptr,
          nullptr, 0);
}
void futex_wake(std::atomic<int>& word) {
  syscall(SYS_futex, reinterpret_cast<int*>(&word), FUTEX_WAKE_PRIVATE, INT_MAX, nullptr, nullptr,
          0);
}

bool wait_policy_is_passive() {
  const char* policy = std::getenv("OMP_WAIT_POLICY");
  return policy && strcasecmp(policy, "passive") == 0;
}

thread_local bool inside_part = false; // on a team thread, or in part 0 on the caller

// One job at a time, handed to every worker by a new generation. The caller writes call, body
// and remaining, then increments generation (release); each worker runs its part and decrements
// remaining (release); the caller returns when remaining is 0 (acquire), so a job's fields are
// never written while a worker still reads them.
struct Team {
  alignas(64) std::atomic<int> generation{0}; // wraps around: only compared for equality
  alignas(64) std::atomic<int> remaining{0};
  alignas(64) std::atomic<int> sleepers{0};        // workers asleep in wait for a job
  alignas(64) std::atomic<int> caller_sleeping{0}; // the caller asleep in wait_for_workers
  detail::PartCall call = nullptr;
  void* body = nullptr;
  bool stop = false;
  // More team threads than CPUs the process may run on: then a waiting thread gives its CPU
  // away at once (a spinning one would hold the CPU the thread it waits for needs).
  bool oversubscribed = false;
  // OMP_WAIT_POLICY=passive (a shared machine, README "Threads"): every waiting thread sleeps.
  const bool passive = wait_policy_is_passive();
  std::vector<std::thread> workers;

  ~Team() { resize(0); }

  // How long a waiting thread spins before it sleeps.
  std::chrono::microseconds spin_time() const {
    return std::chrono::microseconds(oversubscribed || passive ? 0 : kSpinMicroseconds);
  }

  // Returns when done() holds: spinning for spin_time(), then asleep on `word` (a change of
  // word wakes it: the thread that changes it calls wake with the same `sleepers`).
  template <class Done>
  void wait(const std::atomic<int>& word, std::atomic<int>& sleepers, Done done) const {
    const auto start = Clock::now();
    const auto spin_for = spin_time();
    for (unsigned spin = 1; !done(); ++spin) {
      cpu_pause();
      if (spin % 256 == 0 && Clock::now() - start > spin_for) break;
    }
    // seq_cst against wake's change then load of sleepers: either it sees this sleeper and
    // wakes it, or done() here sees the change.
    sleepers.fetch_add(1, std::memory_order_seq_cst);
    for (;;) {
      const int now = word.load(std::memory_order_seq_cst);
      if (done()) break;
      futex_wait(word, now);
    }
    sleepers.fetch_sub(1, std::memory_order_relaxed);
  }
  static void wake(std::atomic<int>& word, const std::atomic<int>& sleepers) {
    if (sleepers.load(std::memory_order_seq_cst) > 0) futex_wake(word);
  }

  void work(int part, int seen) {
    inside_part = true;
    for (;;) {
      wait(generation, sleepers,
           [&] { return generation.load(std::memory_order_acquire) != seen; });
      seen = generation.load(std::memory_order_acquire);
      if (stop) return;
      call(body, part);
      remaining.fetch_sub(1, std::memory_order_seq_cst);
      wake(remaining, caller_sleeping);
    }
  }

  // Hands the job to the workers (all of them take part).
  void start(detail::PartCall c, void* b) {
    call = c, body = b;
    remaining.store(static_cast<int>(workers.size()), std::memory_order_relaxed);
    generation.fetch_add(1, std::memory_order_seq_cst);
    wake(generation, sleepers);
  }

  void wait_for_workers() {
    wait(remaining, caller_sleeping,
         [&] { return remaining.load(std::memory_order_acquire) == 0; });
  }

  // Exactly `count` workers: the old ones stopped and joined first when the count changes.
  void resize(std::size_t count) {
    if (workers.size() == count) return;
    if (!workers.empty()) {
      stop = true;
      start(nullptr, nullptr);
      for (std::thread& w : workers)
        w.join();
      workers.clear();
      stop = false;
    }
    oversubscribed = count + 1 > usable_cpus();
    const int seen = generation.load(std::memory_order_relaxed);
    for (std::size_t k = 0; k < count; ++k)
      workers.emplace_back([this, part = static_cast<int>(k) + 1, seen] { work(part, seen); });
  }
};

Team& team() {
  static Team t;
  return t;
}

} // namespace

namespace detail {

void run_team_parts(int parts, PartCall call, void* body) {
  if (parts <= 1 || inside_part) {
    for (int part = 0; part < std::max(parts, 1); ++part)
      call(body, part);
    return;
  }
  Team& t = team();
  t.resize(static_cast<std::size_t>(parts - 1));
  t.start(call, body);
  inside_part = true;
  std::exception_ptr error;
  try {
    call(body, 0);
  } catch (...) {
    error = std::current_exception();
  }
  inside_part = false;
  t.wait_for_workers();
  if (error) std::rethrow_exception(error);
}

} // namespace detail
} // namespace granudiff
