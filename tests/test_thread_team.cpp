// The team of threads that runs the threaded loops (src/core/thread_team.hpp) and the loops on
// it (src/core/threads.hpp: for_each_part, parallel_for, for_each_task).
//
// References, each exact (brute force: what every part or task did, recorded and counted): every
// part runs once, part 0 on the caller and part k on a thread of its own; the caller returns
// only after every part has returned and sees its writes; the team wakes from its sleep after
// an idle longer than its spin; an exception of part 0 reaches the caller after the other parts
// have finished; a call from inside a part runs its parts on that thread; every index of a
// parallel_for and every task of a for_each_task is visited once.
#include "src/core/thread_team.hpp"
#include "src/core/threads.hpp"

#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

using namespace granudiff;

namespace {

struct PartRecord {
  int calls = 0;
  std::thread::id thread;
};

// One call of run_parts(parts) whose parts each record their call and thread.
std::vector<PartRecord> record_parts(int parts) {
  std::vector<PartRecord> seen(static_cast<std::size_t>(parts));
  auto body = [&](int part) {
    seen[std::size_t(part)].calls += 1;
    seen[std::size_t(part)].thread = std::this_thread::get_id();
  };
  run_parts(parts, body);
  return seen;
}

void check_each_part_once_on_its_thread(int parts) {
  const std::vector<PartRecord> seen = record_parts(parts);
  std::set<std::thread::id> threads;
  for (int part = 0; part < parts; ++part) {
    CHECK(seen[std::size_t(part)].calls == 1);
    threads.insert(seen[std::size_t(part)].thread);
  }
  CHECK(seen[0].thread == std::this_thread::get_id());
  CHECK(static_cast<int>(threads.size()) == parts);
}

} // namespace

TEST_CASE("run_parts: every part once, part 0 on the caller, each other part on its own thread "
          "(1 to 4 parts, the team resized between counts)") {
  const int parts = GENERATE(1, 2, 3, 4, 2);
  check_each_part_once_on_its_thread(parts);
}

TEST_CASE("run_parts: 20000 hand-offs in a row, each part's writes seen by the caller on return") {
  constexpr int parts = 2, rounds = 20000;
  std::vector<long> slot(parts * 16, 0); // a line apart
  long expected = 0, mismatches = 0;
  for (int round = 1; round <= rounds; ++round) {
    auto body = [&](int part) { slot[std::size_t(16 * part)] += round; };
    run_parts(parts, body);
    expected += round;
    for (int part = 0; part < parts; ++part)
      mismatches += slot[std::size_t(16 * part)] != expected;
  }
  CHECK(mismatches == 0);
}

TEST_CASE("run_parts: a team asleep after an idle longer than its spin is woken by the next call") {
  constexpr int parts = 2;
  check_each_part_once_on_its_thread(parts);
  std::this_thread::sleep_for(std::chrono::microseconds(20 * kSpinMicroseconds));
  check_each_part_once_on_its_thread(parts);
}

TEST_CASE("run_parts: an exception of part 0 reaches the caller after the other parts finished") {
  std::atomic<int> finished{0};
  auto body = [&](int part) {
    if (part == 0) throw std::runtime_error("part 0");
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    finished.fetch_add(1);
  };
  CHECK_THROWS_WITH(run_parts(3, body), "part 0");
  CHECK(finished.load() == 2);
  check_each_part_once_on_its_thread(3); // the team still works
}

TEST_CASE(
    "run_parts: a call from inside a part runs its parts one after the other on that thread") {
  constexpr int parts = 2;
  std::vector<std::vector<PartRecord>> inner(parts);
  std::vector<std::thread::id> outer(parts);
  auto body = [&](int part) {
    outer[std::size_t(part)] = std::this_thread::get_id();
    inner[std::size_t(part)] = record_parts(3);
  };
  run_parts(parts, body);
  for (int part = 0; part < parts; ++part)
    for (const PartRecord& r : inner[std::size_t(part)]) {
      CHECK(r.calls == 1);
      CHECK(r.thread == outer[std::size_t(part)]);
    }
}

TEST_CASE("parallel_for and for_each_task on 1, 2 and 3 threads: every index and task once") {
  const int threads = GENERATE(1, 2, 3);
  use_threads({threads, "test"});
  constexpr long n = 10007; // above kParallelMin, not a multiple of 2 or 3
  std::vector<int> visits(n, 0);
  parallel_for(n, [v = visits.data()](long i) { v[i] += 1; });
  long wrong = 0;
  for (long i = 0; i < n; ++i)
    wrong += visits[std::size_t(i)] != 1;
  CHECK(wrong == 0);

  constexpr long tasks = 97;
  std::vector<std::atomic<int>> done(tasks);
  std::vector<std::atomic<int>> parts_used(static_cast<std::size_t>(threads));
  for_each_task(tasks, true, [&](long task, int part) {
    done[std::size_t(task)].fetch_add(1);
    parts_used[std::size_t(part)].fetch_add(1);
  });
  wrong = 0;
  for (long t = 0; t < tasks; ++t)
    wrong += done[std::size_t(t)].load() != 1;
  CHECK(wrong == 0);
  long total = 0;
  for (auto& p : parts_used)
    total += p.load();
  CHECK(total == tasks);
  use_threads({1, "test"});
}
