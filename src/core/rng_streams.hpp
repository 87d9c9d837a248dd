#pragma once
// Every random stream of granudiff, in one place. A stream id is part of the Philox key,
// so streams never overlap whatever the seed.
#include <cstdint>

namespace granudiff {

enum class Stream : std::uint32_t {
  kicks = 1,     // agitation kicks: counter (step, disk)
  placement = 2, // random initial placement: counter (attempt, disk)
  traces = 3,    // the disks of /traces (src/observables/traces.cpp): counter (draw, 0)
};

} // namespace granudiff
