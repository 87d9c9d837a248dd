// prefault (src/core/prefault.hpp) against the kernel's own account of a mapping: mincore(2)
// says which pages of a fresh anonymous mapping are resident, before and after the call (a
// fresh mapping has none; after it, every whole page inside the range must be), and the bytes
// of a filled buffer are compared with the values written before the call (exact). Buffers
// under kPrefaultMinBytes are left alone.
#include "src/core/prefault.hpp"

#include <catch2/catch.hpp>
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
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

TEST_CASE("prefault and mapped_vector keep a buffer's contents (the values written before, exact)",
          "[prefault]") {
  std::vector<std::int64_t> v(std::size_t(1) << 18); // 2 MiB
  for (std::size_t k = 0; k < v.size(); ++k)
    v[k] = static_cast<std::int64_t>(k * 2654435761u);
  REQUIRE(prefault(v.data(), v.size() * sizeof(v[0])));
  std::size_t changed = 0;
  for (std::size_t k = 0; k < v.size(); ++k)
    changed += v[k] != static_cast<std::int64_t>(k * 2654435761u);
  CHECK(changed == 0);
  const std::vector<double> w = mapped_vector(std::size_t(300000), 1.5);
  REQUIRE(w.size() == 300000);
  std::size_t wrong = 0;
  for (double x : w)
    wrong += x != 1.5;
  CHECK(wrong == 0);
}
