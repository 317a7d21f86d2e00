// libFuzzer target for the TUM trajectory reader (io/map_writers.h ParseTum), which `adit eval
// relations` and `adit eval trajectory` read. Invariants, not just "no crash":
//   - an Error's message is "fuzz.tum:LINE: ..." with 1 <= LINE <= the number of lines;
//   - otherwise every pose is finite, every stamp within +-9e9 s, and the trajectory written
//     back (TumText) reads back with the same positions, the stamps within 2 us (a double's
//     seconds carry ~1 us at 9e9 s) and the yaw within 1e-9 rad.
// Run: ./fuzz/tum_fuzz -max_total_time=60 fuzz/corpus/tum
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "io/map_writers.h"
#include "text_error_checks.h"

namespace {

constexpr const char* kName = "fuzz.tum";

[[noreturn]] void Fail(const std::string& why) { adit::fuzz::Fail("tum_fuzz", why); }

void CheckTrajectory(const std::vector<adit::StampedPose>& trajectory) {
  for (const adit::StampedPose& p : trajectory) {
    if (!std::isfinite(p.T_map_base.x_m) || !std::isfinite(p.T_map_base.y_m) || !std::isfinite(p.T_map_base.yaw_rad)) {
      Fail("non-finite pose");
    }
    if (p.time_us > 9'000'000'000'000'000 || p.time_us < -9'000'000'000'000'000) Fail("stamp out of range accepted");
  }
  const adit::Outcome<std::vector<adit::StampedPose>> again = adit::ParseTum(adit::TumText(trajectory), kName);
  if (!again.ok()) Fail("written trajectory does not read back: " + again.error().message);
  if (again.value().size() != trajectory.size()) Fail("write -> read changed the pose count");
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    const adit::StampedPose& a = trajectory[i];
    const adit::StampedPose& b = again.value()[i];
    if (a.time_us - b.time_us > 2 || b.time_us - a.time_us > 2) Fail("write -> read changed a stamp");
    if (a.T_map_base.x_m != b.T_map_base.x_m || a.T_map_base.y_m != b.T_map_base.y_m) Fail("write -> read moved a pose");
    if (!(std::abs(std::remainder(a.T_map_base.yaw_rad - b.T_map_base.yaw_rad, 2.0 * M_PI)) <= 1e-9)) {
      Fail("write -> read turned a pose");
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const adit::Outcome<std::vector<adit::StampedPose>> trajectory = adit::ParseTum(text, kName);
  if (trajectory.ok()) {
    CheckTrajectory(trajectory.value());
  } else {
    adit::fuzz::CheckLineError("tum_fuzz", kName, trajectory.error(), text);
  }
  return 0;
}
