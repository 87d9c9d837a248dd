#pragma once
// Counter-based noise (Random123 Philox4x32-10). Key = (64-bit seed split in two words) mixed
// with the stream id; counter = (step low, step high, disk, stream). No state: the same
// (seed, stream, step, disk) gives the same numbers on any thread count and after a restart.
#include "src/core/rng_streams.hpp"

#include <Random123/philox.h>
#include <array>
#include <cstdint>

namespace granudiff {

class CounterRng {
public:
  CounterRng(std::uint64_t seed, Stream stream)
      : key_{{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32)}},
        stream_(static_cast<std::uint32_t>(stream)) {}

  // Two independent uniform doubles in the open interval (0, 1), 53 random bits each
  // (the centre of their 2^-53 bin, so neither 0 nor 1 occurs).
  std::array<double, 2> uniform2(std::uint64_t step, std::uint32_t index) const {
    r123::Philox4x32::ctr_type ctr{
        {static_cast<std::uint32_t>(step), static_cast<std::uint32_t>(step >> 32), index, stream_}};
    auto r = r123::Philox4x32()(ctr, key_);
    return {to_unit(r[0], r[1]), to_unit(r[2], r[3])};
  }

  // Four independent uniform doubles in (0, 1), 32 random bits each (the centre of their 2^-32
  // bin): one Philox call, for noise whose resolution may be coarse (the bounded kicks serve
  // two disks with one call).
  std::array<double, 4> uniform4_32(std::uint64_t step, std::uint32_t index) const {
    r123::Philox4x32::ctr_type ctr{
        {static_cast<std::uint32_t>(step), static_cast<std::uint32_t>(step >> 32), index, stream_}};
    auto r = r123::Philox4x32()(ctr, key_);
    return {to_unit32(r[0]), to_unit32(r[1]), to_unit32(r[2]), to_unit32(r[3])};
  }

private:
  static double to_unit32(std::uint32_t bits) {
    return (static_cast<double>(bits) + 0.5) * 0x1.0p-32;
  }
  static double to_unit(std::uint32_t lo, std::uint32_t hi) {
    std::uint64_t bits = ((static_cast<std::uint64_t>(hi) << 32) | lo) >> 11;
    return (static_cast<double>(bits) + 0.5) * 0x1.0p-53;
  }
  r123::Philox4x32::key_type key_;
  std::uint32_t stream_;
};

} // namespace granudiff
