#pragma once
// Large buffers mapped at once before they are written. A buffer of 128 KiB and more comes from
// mmap (M_MMAP_THRESHOLD, src/cli/main.cpp), and its first write costs a page fault per 4 KiB
// page: 8 us each in the virtual machine of the bench, where one madvise(MADV_POPULATE_WRITE)
// maps the same pages at 0.4 to 0.7 us each (studies/bench/PROFILE.md, "Round ten"). For the
// arrays of a neighbour-list rebuild, when they outgrow the buffers they keep. Contents are
// unchanged; smaller buffers (from the heap, mostly mapped already), and kernels without the
// call (before Linux 5.14), fault page by page as before.
#include <cstddef>
#include <vector>

namespace granudiff {

inline constexpr std::size_t kPrefaultMinBytes = std::size_t(128) << 10;

// Maps the whole pages inside [data, data + bytes) for writing, the whole 2 MiB pages inside it
// as transparent huge pages where the kernel allows them (MADV_HUGEPAGE: one fault for 512
// pages). Returns whether it mapped them (false: under kPrefaultMinBytes, or the kernel refused).
bool prefault(void* data, std::size_t bytes);

// v.reserve(n), the reserved pages mapped.
template <class T> void reserve_mapped(std::vector<T>& v, std::size_t n) {
  v.reserve(n);
  prefault(v.data(), v.capacity() * sizeof(T));
}

// v.resize(n) for a caller that overwrites every element. When that outgrows its capacity, the
// old buffer is freed first (the two are never held together: the peak memory) and the new one
// has room for n + n / 16 (a list a few pairs longer at the next build fits), its first n
// elements' pages mapped; nothing is copied. Else the buffer it has.
template <class T> void resize_for_overwrite(std::vector<T>& v, std::size_t n) {
  if (n > v.capacity()) {
    std::vector<T>().swap(v);
    v.reserve(n + n / 16);
    prefault(v.data(), n * sizeof(T));
  }
  v.resize(n);
}

} // namespace granudiff
