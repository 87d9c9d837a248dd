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

  // uniform4_32 for the kLanes consecutive indices first .. first + kLanes - 1 at once, bit for
  // bit: out[w][j] is word w of index first + j. Philox4x32-10 written as loops over the lanes
  // (the 32 x 32 -> 64-bit products of its rounds), which the compiler vectorises; the words are
  // Random123's (tests/test_free_disks.cpp compares the kicks with uniform4_32).
  static constexpr int kLanes = 16;
  void uniform4_32_lanes(std::uint64_t step, std::uint32_t first, double out[4][kLanes]) const {
    std::uint32_t c0[kLanes], c1[kLanes], c2[kLanes], c3[kLanes];
    for (int j = 0; j < kLanes; ++j) {
      c0[j] = static_cast<std::uint32_t>(step);
      c1[j] = static_cast<std::uint32_t>(step >> 32);
      c2[j] = first + static_cast<std::uint32_t>(j);
      c3[j] = stream_;
    }
    std::uint32_t k0 = key_[0], k1 = key_[1];
#pragma GCC unroll 1
    for (int round = 0; round < 10; ++round) {
      if (round > 0) k0 += 0x9E3779B9u, k1 += 0xBB67AE85u; // the key schedule (Weyl sequence)
#pragma omp simd
      for (int j = 0; j < kLanes; ++j) {
        const std::uint64_t p0 = std::uint64_t{0xD2511F53u} * c0[j];
        const std::uint64_t p1 = std::uint64_t{0xCD9E8D57u} * c2[j];
        const std::uint32_t n0 = static_cast<std::uint32_t>(p1 >> 32) ^ c1[j] ^ k0;
        const std::uint32_t n2 = static_cast<std::uint32_t>(p0 >> 32) ^ c3[j] ^ k1;
        c1[j] = static_cast<std::uint32_t>(p1);
        c3[j] = static_cast<std::uint32_t>(p0);
        c0[j] = n0;
        c2[j] = n2;
      }
    }
    for (int j = 0; j < kLanes; ++j) {
      out[0][j] = to_unit32(c0[j]);
      out[1][j] = to_unit32(c1[j]);
      out[2][j] = to_unit32(c2[j]);
      out[3][j] = to_unit32(c3[j]);
    }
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
