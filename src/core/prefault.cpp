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
  return last > first &&
         madvise(reinterpret_cast<void*>(first), last - first, MADV_POPULATE_WRITE) == 0;
#else
  (void)data, (void)bytes;
  return false;
#endif
}

} // namespace granudiff
