#include "control/number_text.h"

#include <charconv>
#include <cmath>

namespace adit {

std::string FormatFixed2(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[64];
  const std::to_chars_result result =
      std::to_chars(buffer, buffer + sizeof(buffer), value, std::chars_format::fixed, 2);
  if (result.ec != std::errc()) return "?";  // |value| > 1e60: not a distance or a speed
  std::string text(buffer, result.ptr);
  if (text == "-0.00") text = "0.00";
  return text;
}

}  // namespace adit
