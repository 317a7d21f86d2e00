// Locale-free, compiler-independent spelling of the figures in reason sentences:
// std::to_chars in fixed notation (never printf or iostreams, whose output depends on the
// locale), and integer arithmetic for times. Golden traces compare these bytes.
#pragma once

#include <string>

#include "base/time.h"

namespace adit {

// `value` with exactly two decimals, "1.62"; -0.00 is spelled "0.00"; non-finite "nan"/"inf".
std::string Fixed2(double value);

// A duration in seconds with two decimals, rounded half away from zero: 5'204'999 -> "5.20".
std::string Seconds2(TimeUs duration_us);

}  // namespace adit
