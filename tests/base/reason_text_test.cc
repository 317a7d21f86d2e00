// Tests of the figure spelling in reason sentences (base/reason_text.h): fixed two
// decimals, correctly rounded from the exact binary value, no locale, one spelling of zero.
#include <catch2/catch.hpp>

#include <limits>

#include "base/reason_text.h"

namespace adit {
namespace {

TEST_CASE("Fixed2 spells numbers with two decimals") {
  CHECK(Fixed2(1.62) == "1.62");
  CHECK(Fixed2(1.5) == "1.50");
  CHECK(Fixed2(2.0) == "2.00");
  CHECK(Fixed2(3000.125) == "3000.12");  // exactly halfway in binary: round half to even
  CHECK(Fixed2(1.005) == "1.00");        // 1.005 is 1.00499999999999989... in binary
  CHECK(Fixed2(-0.7854) == "-0.79");
  CHECK(Fixed2(-0.001) == "0.00");       // no "-0.00"
  CHECK(Fixed2(0.0) == "0.00");
  CHECK(Fixed2(std::numeric_limits<double>::quiet_NaN()) == "nan");
  CHECK(Fixed2(-std::numeric_limits<double>::infinity()) == "-inf");
}

TEST_CASE("Seconds2 spells microseconds as seconds with two decimals, exactly") {
  CHECK(Seconds2(5'000'000) == "5.00");
  CHECK(Seconds2(5'004'999) == "5.00");
  CHECK(Seconds2(5'005'000) == "5.01");  // half away from zero
  CHECK(Seconds2(50'000) == "0.05");
  CHECK(Seconds2(7'200'000'000) == "7200.00");
  CHECK(Seconds2(0) == "0.00");
  CHECK(Seconds2(-1'250'000) == "-1.25");
  CHECK(Seconds2(-4'000) == "0.00");
  CHECK(Seconds2(std::numeric_limits<TimeUs>::min()) == "-9223372036854.78");
}

}  // namespace
}  // namespace adit
