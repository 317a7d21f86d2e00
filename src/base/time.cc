#include "base/time.h"

#include <cmath>

namespace adit {

TimeUs SecondsToUs(double seconds) { return static_cast<TimeUs>(std::llround(seconds * 1e6)); }

}  // namespace adit
