#include "base/vehicle.h"

namespace adit {

bool VehicleParams::IsValid(std::string* why) const {
  auto fail = [why](const char* text) {
    if (why != nullptr) *why = text;
    return false;
  };
  if (!(width_m > 0 && width_m < 10)) return fail("vehicle.width_m must be in (0, 10)");
  if (!(length_m > 0 && length_m < 20)) return fail("vehicle.length_m must be in (0, 20)");
  if (!(height_m > 0 && height_m < 10)) return fail("vehicle.height_m must be in (0, 10)");
  if (!(speed_mps_max > 0 && speed_mps_max <= 5)) return fail("vehicle.speed_mps_max must be in (0, 5]");
  if (!(curvature_inv_m_max > 0 && curvature_inv_m_max <= 10)) return fail("vehicle.curvature_inv_m_max must be in (0, 10]");
  if (!(decel_mps2 > 0 && decel_mps2 <= 20)) return fail("vehicle.decel_mps2 must be in (0, 20]");
  if (!(latency_s >= 0 && latency_s <= 5)) return fail("vehicle.latency_s must be in [0, 5]");
  return true;
}

}  // namespace adit
