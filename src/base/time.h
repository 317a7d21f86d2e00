// Time in adit is an integer count of microseconds, never a double: integer time makes
// every comparison and difference exact, so the same frames give the same decisions on
// every compiler and build type (docs/determinism.md).
#pragma once

#include <cstdint>

namespace adit {

using TimeUs = std::int64_t;

constexpr TimeUs kUsPerSecond = 1'000'000;

// Seconds (as found in real logs) to microseconds, rounded to the nearest microsecond.
// Only importers call this; the core never sees a floating-point time.
TimeUs SecondsToUs(double seconds);

constexpr double UsToSeconds(TimeUs time_us) { return static_cast<double>(time_us) * 1e-6; }

}  // namespace adit
