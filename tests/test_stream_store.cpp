// zero_streaming (src/core/stream_store.hpp). Reference, exact (brute force): every element of
// the range is +0.0 afterwards and every element outside it keeps its value, for each start
// alignment and for counts 0 to 40 and one of many lines.
#include "src/core/stream_store.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

using namespace granudiff;

TEST_CASE("zero_streaming zeroes exactly its range, at any start and count", "[memory]") {
  for (const std::size_t count : {0, 1, 2, 3, 4, 5, 7, 8, 9, 15, 16, 17, 31, 40, 100003}) {
    for (std::size_t start = 0; start < 8; ++start) {
      CAPTURE(count, start);
      std::vector<double> a(count + 16, -7.5);
      zero_streaming(a.data() + start, count);
      bool exact = true;
      for (std::size_t k = 0; k < a.size(); ++k) {
        const bool inside = k >= start && k < start + count;
        exact &= inside ? a[k] == 0.0 && !std::signbit(a[k]) : a[k] == -7.5;
      }
      CHECK(exact);
    }
  }
}
