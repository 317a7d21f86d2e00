// Seconds from real logs become integer microseconds, rounded to nearest, exactly for the
// epoch stamps of the benchmark logs.
#include <catch2/catch.hpp>

#include "base/time.h"

namespace adit {

TEST_CASE("seconds round to the nearest microsecond") {
  CHECK(SecondsToUs(0.0) == 0);
  CHECK(SecondsToUs(1.0000004) == 1'000'000);
  CHECK(SecondsToUs(1.0000006) == 1'000'001);
  CHECK(SecondsToUs(-0.5) == -500'000);
  // An Intel stamp: 976052857.34 s is representable to ~1e-7 s in a double.
  CHECK(SecondsToUs(976052857.34) == 976052857'340000);
  CHECK(UsToSeconds(1'500'000) == 1.5);
}

}  // namespace adit
