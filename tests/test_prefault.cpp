// prefault (src/core/prefault.hpp) against the kernel's own account of a mapping: mincore(2)
// says which pages of a fresh anonymous mapping are resident, before and after the call (a
// fresh mapping has none; after it, every whole page inside the range must be), and the bytes
// of a filled buffer are compared with the values written before the call (exact). Buffers
// under kPrefaultMinBytes are left alone. The huge pages against the kernel's account of the
// mapping in /proc/self/smaps (AnonHugePages), where its transparent huge pages are not "never".
#include "src/core/prefault.hpp"

#include <catch2/catch.hpp>
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using namespace granudiff;

namespace {

// Resident pages of [p, p + bytes), p page aligned.
std::size_t resident_pages(void* p, std::size_t bytes) {
  const std::size_t page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
  std::vector<unsigned char> in((bytes + page - 1) / page);
  REQUIRE(mincore(p, bytes, in.data()) == 0);
  std::size_t count = 0;
  for (unsigned char c : in)
    count += c & 1;
  return count;
}

// AnonHugePages (kB) of the mapping holding `p`, from /proc/self/smaps.
long anon_huge_kb(const void* p) {
  std::ifstream smaps("/proc/self/smaps");
  const auto at = reinterpret_cast<std::uintptr_t>(p);
  std::string line;
  bool inside = false;
  while (std::getline(smaps, line)) {
    std::uintptr_t start = 0, end = 0;
    char dash = 0;
    std::istringstream head(line);
    if (head >> std::hex >> start >> dash >> end && dash == '-') {
      inside = start <= at && at < end;
      continue;
    }
    long kb = 0;
    if (inside && std::sscanf(line.c_str(), "AnonHugePages: %ld kB", &kb) == 1) return kb;
  }
  return -1;
}

bool huge_pages_possible() {
  std::ifstream mode("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string text;
  std::getline(mode, text);
  return !text.empty() && text.find("[never]") == std::string::npos;
}

} // namespace

TEST_CASE("prefault maps every whole page of a fresh 4 MiB mapping inside the range (mincore), "
          "and leaves a smaller range unmapped",
          "[prefault]") {
  const std::size_t page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
  const std::size_t bytes = std::size_t(4) << 20, pages = bytes / page;
  void* map = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  REQUIRE(map != MAP_FAILED);
  auto* base = static_cast<unsigned char*>(map);
  CHECK(resident_pages(map, bytes) == 0);
  // Under the threshold: nothing is mapped.
  CHECK_FALSE(prefault(base + 16, kPrefaultMinBytes - 32));
  CHECK(resident_pages(map, bytes) == 0);
  // From 16 bytes in (as a heap block starts) to the end: the first, partial page is left out.
  REQUIRE(prefault(base + 16, bytes - 16));
  CHECK(resident_pages(map, bytes) == pages - 1);
  CHECK(resident_pages(base + page, bytes - page) == pages - 1);
  munmap(map, bytes);
}

TEST_CASE("prefault keeps a buffer's contents (the values written before, exact)", "[prefault]") {
  std::vector<std::int64_t> v(std::size_t(1) << 18); // 2 MiB
  for (std::size_t k = 0; k < v.size(); ++k)
    v[k] = static_cast<std::int64_t>(k * 2654435761u);
  REQUIRE(prefault(v.data(), v.size() * sizeof(v[0])));
  std::size_t changed = 0;
  for (std::size_t k = 0; k < v.size(); ++k)
    changed += v[k] != static_cast<std::int64_t>(k * 2654435761u);
  CHECK(changed == 0);
}

TEST_CASE("prefault backs the whole 2 MiB pages of its range with huge pages (smaps), where the "
          "kernel allows them",
          "[prefault]") {
  const std::size_t huge = std::size_t(2) << 20;
  void* map = mmap(nullptr, 5 * huge, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  REQUIRE(map != MAP_FAILED);
  // From 16 bytes into the first whole huge page of the mapping to 16 bytes into the fourth:
  // the second and third are whole (2 x 2048 kB), the first and fourth are not.
  const std::uintptr_t aligned = (reinterpret_cast<std::uintptr_t>(map) + huge - 1) / huge * huge;
  auto* first = reinterpret_cast<unsigned char*>(aligned);
  REQUIRE(prefault(first + 16, 3 * huge));
  if (!huge_pages_possible()) {
    WARN("transparent huge pages are off in this kernel: only the mapping is checked");
  } else {
    CHECK(anon_huge_kb(first + huge) == 4096);
    CHECK(anon_huge_kb(first) == 0);
  }
  CHECK(resident_pages(first, 4 * huge) == 3 * huge / sysconf(_SC_PAGESIZE) - 1); // not page 0
  munmap(map, 5 * huge);
}

// Reference: the contract of resize_for_overwrite, checked on the vector itself: growing past
// the capacity gives room for n + n / 16; a size within the capacity keeps the buffer (no new
// mapping at the next list build).
TEST_CASE("resize_for_overwrite: room for 1/16 more when it grows, and the same buffer when the "
          "size fits",
          "[prefault]") {
  std::vector<double> v(1000, 1.0);
  const std::size_t n = 300000;
  resize_for_overwrite(v, n);
  REQUIRE(v.size() == n);
  CHECK(v.capacity() == n + n / 16);
  const double* buffer = v.data();
  resize_for_overwrite(v, n + n / 16);
  CHECK(v.data() == buffer);
  resize_for_overwrite(v, 1000);
  CHECK(v.size() == 1000);
  CHECK(v.data() == buffer);
}
