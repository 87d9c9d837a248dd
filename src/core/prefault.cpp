#include "src/core/prefault.hpp"

#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>

namespace granudiff {

bool prefault(void* data, std::size_t bytes) {
#ifdef MADV_POPULATE_WRITE
  if (bytes < kPrefaultMinBytes) return false;
  const std::uintptr_t page = static_cast<std::uintptr_t>(sysconf(_SC_PAGESIZE));
  const std::uintptr_t begin = reinterpret_cast<std::uintptr_t>(data);
  const std::uintptr_t first = (begin + page - 1) / page * page,
                       last = (begin + bytes) / page * page;
  if (last <= first) return false;
  // The whole 2 MiB pages inside in huge pages (advice only: none where the kernel has none).
  const std::uintptr_t huge = std::uintptr_t(2) << 20;
  const std::uintptr_t huge_first = (first + huge - 1) / huge * huge,
                       huge_last = last / huge * huge;
  if (huge_last > huge_first)
    madvise(reinterpret_cast<void*>(huge_first), huge_last - huge_first, MADV_HUGEPAGE);
  return madvise(reinterpret_cast<void*>(first), last - first, MADV_POPULATE_WRITE) == 0;
#else
  (void)data, (void)bytes;
  return false;
#endif
}

} // namespace granudiff
