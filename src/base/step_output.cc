#include "base/step_output.h"

namespace adit {

bool Command::operator==(const Command& other) const {
  return speed_mps == other.speed_mps && curvature_inv_m == other.curvature_inv_m &&
         tilt_scan_request == other.tilt_scan_request && stop == other.stop;
}

const char* MissionStateName(MissionState state) {
  switch (state) {
    case MissionState::kIdle: return "idle";
    case MissionState::kExplore: return "explore";
    case MissionState::kScan: return "scan";
    case MissionState::kBlocked: return "blocked";
    case MissionState::kRetract: return "retract";
    case MissionState::kExited: return "exited";
    case MissionState::kAborted: return "aborted";
  }
  return "unknown";
}

}  // namespace adit
