#include "base/reason_text.h"

#include <charconv>
#include <cmath>
#include <cstdint>

namespace adit {

std::string Fixed2(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[64];
  const std::to_chars_result result =
      std::to_chars(buffer, buffer + sizeof(buffer), value, std::chars_format::fixed, 2);
  if (result.ec != std::errc()) return "?";  // only for |value| > 1e60: not a reading
  std::string text(buffer, result.ptr);
  if (text == "-0.00") text = "0.00";  // one spelling for one value
  return text;
}

std::string Seconds2(TimeUs duration_us) {
  const bool negative = duration_us < 0;
  // Unsigned arithmetic so that even INT64_MIN has a magnitude.
  std::uint64_t magnitude = negative ? 0 - static_cast<std::uint64_t>(duration_us)
                                     : static_cast<std::uint64_t>(duration_us);
  const std::uint64_t centiseconds = (magnitude + 5000) / 10000;
  const std::uint64_t fraction = centiseconds % 100;
  std::string text = negative && centiseconds != 0 ? "-" : "";
  text += std::to_string(centiseconds / 100);
  text += fraction < 10 ? ".0" : ".";
  text += std::to_string(fraction);
  return text;
}

}  // namespace adit
