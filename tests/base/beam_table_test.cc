// The beam cos/sin table (base/beam_table.h) gives exactly std::cos and std::sin of each beam
// angle, for several geometries in turn, and past its bound.
#include <catch2/catch.hpp>

#include <cmath>

#include "base/beam_table.h"

namespace adit {
namespace {

void CheckExact(double angle_min_rad, double increment_rad, std::size_t beams) {
  const BeamTable& t = BeamCosSin(angle_min_rad, increment_rad, beams);
  REQUIRE(t.cos_a.size() == beams);
  REQUIRE(t.sin_a.size() == beams);
  for (std::size_t i = 0; i < beams; ++i) {
    const double a = angle_min_rad + static_cast<double>(i) * increment_rad;
    CHECK(t.cos_a[i] == std::cos(a));  // bit for bit, not approximately
    CHECK(t.sin_a[i] == std::sin(a));
  }
}

TEST_CASE("the beam table is std::cos and std::sin exactly, geometry after geometry") {
  CheckExact(-1.5707963267948966, 0.017453292519943295, 181);  // a 180-deg, 1-deg scan
  CheckExact(-2.0943951023931957, 0.0043633231299858239, 961);
  CheckExact(-1.5707963267948966, 0.017453292519943295, 181);  // the first again (remembered)
  CheckExact(-1.5707963267948966, 0.017453292519943295, 90);   // same angles, fewer beams
  for (int k = 0; k < 12; ++k) CheckExact(-1.0 - 0.01 * k, 0.01, 20);  // past the bound of 8
  CheckExact(-2.0943951023931957, 0.0043633231299858239, 961);        // evicted, remade
  CHECK(BeamCosSin(0.0, 0.1, 0).cos_a.empty());
}

}  // namespace
}  // namespace adit
