#pragma once
// Zeroing an array far larger than the caches without reading it first. A plain store first
// reads the line it writes (for ownership); a non-temporal (streaming) store writes whole lines
// to memory without that read and without keeping them in the caches. For arrays whose next
// reader finds them in memory anyway: the pair loop's forces in a state of 1e5 disks and more
// (models/disk_model.hpp; studies/bench/PROFILE.md, round seventeen). Below that size the
// plain loop wins (the array stays in the caches for the pair loop).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace granudiff {

// Sets p[0 .. count) to +0.0 with streaming stores (plain stores for a first element off a
// 16-byte boundary and a last odd one), then fences them: later loads of this thread, and of a
// thread that synchronises with it afterwards, see the zeros.
inline void zero_streaming(double* p, std::size_t count) {
#if defined(__SSE2__)
  std::size_t k = 0;
  if (count > 0 && reinterpret_cast<std::uintptr_t>(p) % 16 != 0) p[k++] = 0;
  const __m128d zero = _mm_setzero_pd();
  for (; k + 2 <= count; k += 2)
    _mm_stream_pd(p + k, zero);
  if (k < count) p[k] = 0;
  _mm_sfence();
#else
  std::fill(p, p + count, 0.0);
#endif
}

} // namespace granudiff
