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

// One job at a time. The caller writes the job's line (call, body, stop, then generation, a
// release); each worker reads it with one transfer, runs its part and writes the generation it
// ran into its own line (`done`, release), which the caller reads: two one-way transfers of a
// line per hand-off, none of a line that both write. The caller returns when every worker's done
// holds the job's generation (acquire), so a job's fields are never written while a worker
// still reads them.
struct Team {
  struct alignas(64) Job {
    std::atomic<int> generation{0}; // wraps around: only compared for equality
    detail::PartCall call = nullptr;
    void* body = nullptr;
    bool stop = false;
  };
  struct alignas(64) Done {
    std::atomic<int> generation{0}; // the last job this worker finished
  };
  Job job;
  alignas(64) std::atomic<int> sleepers{0};        // workers asleep in wait for a job
  alignas(64) std::atomic<int> caller_sleeping{0}; // the caller asleep in wait_for_workers
  // More team threads than CPUs the process may run on: then a waiting thread gives its CPU
  // away at once (a spinning one would hold the CPU the thread it waits for needs).
  bool oversubscribed = false;
  // OMP_WAIT_POLICY=passive (a shared machine, README "Threads"): every waiting thread sleeps.
  const bool passive = wait_policy_is_passive();
  std::unique_ptr<Done[]> done; // one per worker
  std::vector<std::thread> workers;

  ~Team() { resize(0); }

  // How long a waiting thread spins before it sleeps.
  std::chrono::microseconds spin_time() const {
    return std::chrono::microseconds(oversubscribed || passive ? 0 : kSpinMicroseconds);
  }

  // Returns when done() holds: spinning for spin_time(), then asleep on `word`, counted in
  // `asleep` (a change of word wakes it: the thread that changes it calls wake with the same
  // count).
  template <class Ready>
  void wait(const std::atomic<int>& word, std::atomic<int>& asleep, Ready done) const {
    const auto start = Clock::now();
    const auto spin_for = spin_time();
    for (unsigned spin = 1; !done(); ++spin) {
      cpu_pause();
      if (spin % 256 == 0 && Clock::now() - start > spin_for) break;
    }
    // seq_cst against wake's change then load of sleepers: either it sees this sleeper and
    // wakes it, or done() here sees the change.
    asleep.fetch_add(1, std::memory_order_seq_cst);
    for (;;) {
      const int now = word.load(std::memory_order_seq_cst);
      if (done()) break;
      futex_wait(word, now);
    }
    asleep.fetch_sub(1, std::memory_order_relaxed);
  }
  // After a release store to `word`: wakes its sleepers. The fence orders the store before the
  // load of sleepers (against wait's increment then load of word, both seq_cst): either the
  // sleeper sees the store, or this sees the sleeper.
  static void wake(std::atomic<int>& word, const std::atomic<int>& asleep) {
    std::atomic_thread_fence(std::memory_order_seq_cst);
    if (asleep.load(std::memory_order_relaxed) > 0) futex_wake(word);
  }

  void work(int part, int seen) {
    inside_part = true;
    std::atomic<int>& finished = done[std::size_t(part - 1)].generation;
    for (;;) {
      wait(job.generation, sleepers,
           [&] { return job.generation.load(std::memory_order_acquire) != seen; });
      seen = job.generation.load(std::memory_order_acquire);
      if (job.stop) return;
      job.call(job.body, part);
      finished.store(seen, std::memory_order_release);
      wake(finished, caller_sleeping); // its fence delays this thread, not the caller's read
    }
  }

  // Hands the job to the workers (all of them take part), then wakes the workers that sleep.
  // The store is a release, not seq_cst: a seq_cst store (xchg) would hold the caller until
  // the line came back from the worker that read it last, a round trip between the cores
  // before part 0 starts. Without the fence the load of sleepers may miss a worker just going
  // to sleep, so the caller calls wake_late after its own part, when the fence costs nothing.
  void start(detail::PartCall c, void* b) {
    job.call = c, job.body = b;
    job.generation.store(job.generation.load(std::memory_order_relaxed) + 1,
                         std::memory_order_release); // only the caller writes it
    if (sleepers.load(std::memory_order_relaxed) > 0) futex_wake(job.generation);
  }
  void wake_late() { wake(job.generation, sleepers); }

  void wait_for_workers() {
    const int g = job.generation.load(std::memory_order_relaxed);
    for (std::size_t k = 0; k < workers.size(); ++k) {
      const std::atomic<int>& finished = done[k].generation;
      wait(finished, caller_sleeping,
           [&] { return finished.load(std::memory_order_acquire) == g; });
    }
  }

  // Exactly `count` workers: the old ones stopped and joined first when the count changes.
  void resize(std::size_t count) {
    if (workers.size() == count) return;
    if (!workers.empty()) {
      job.stop = true;
      start(nullptr, nullptr);
      wake_late();
      for (std::thread& w : workers)
        w.join();
      workers.clear();
      job.stop = false;
    }
    oversubscribed = static_cast<int>(count) + 1 > affinity_cpus();
    const int seen = job.generation.load(std::memory_order_relaxed);
    done = std::make_unique<Done[]>(count);
    for (std::size_t k = 0; k < count; ++k) {
      done[k].generation.store(seen, std::memory_order_relaxed);
      workers.emplace_back([this, part = static_cast<int>(k) + 1, seen] { work(part, seen); });
    }
  }
};

Team& team() {
  static Team t;
  return t;
}

} // namespace

int affinity_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) != 0) return 1;
  return std::max(1, CPU_COUNT(&set));
}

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
  t.wake_late();
  t.wait_for_workers();
  if (error) std::rethrow_exception(error);
}

} // namespace detail
} // namespace granudiff
