#include "mission/state_chart.h"

namespace adit {

const char* TransitionIdName(TransitionId id) {
  switch (id) {
    case TransitionId::kT1Start: return "T1";
    case TransitionId::kT2OperatorAbort: return "T2";
    case TransitionId::kT3MethaneAbort: return "T3";
    case TransitionId::kT4MethaneRetract: return "T4";
    case TransitionId::kT5GasTimeout: return "T5";
    case TransitionId::kT6TimeBudget: return "T6";
    case TransitionId::kT7DistanceBudget: return "T7";
    case TransitionId::kT8OperatorReturn: return "T8";
    case TransitionId::kT9LaserTimeout: return "T9";
    case TransitionId::kT10LaserBack: return "T10";
    case TransitionId::kT11OperatorResume: return "T11";
    case TransitionId::kT12ScanDue: return "T12";
    case TransitionId::kT13ScanComplete: return "T13";
    case TransitionId::kT14ScanTimeout: return "T14";
    case TransitionId::kT15Exit: return "T15";
    case TransitionId::kT16NoPathAhead: return "T16";
    case TransitionId::kT17DriveOut: return "T17";
    case TransitionId::kT18RetractBlocked: return "T18";
  }
  return "T?";
}

bool IsTerminal(MissionState state) {
  return state == MissionState::kExited || state == MissionState::kAborted;
}

bool StateAllowsMotion(MissionState state) {
  return state == MissionState::kExplore || state == MissionState::kRetract;
}

// The union of the from -> to pairs of T1..T17 (docs/state-chart.md, "Transitions").
bool IsAllowedTransition(MissionState from, MissionState to) {
  using S = MissionState;
  if (from == to || IsTerminal(from)) return false;
  if (to == S::kAborted) return true;  // T2, T3 from every non-terminal state
  switch (from) {
    case S::kIdle: return to == S::kExplore;  // T1
    case S::kExplore:                         // T4-T8, T9, T12, T16
      return to == S::kRetract || to == S::kBlocked || to == S::kScan;
    case S::kScan:  // T4-T8, T9, T13, T14
      return to == S::kRetract || to == S::kBlocked || to == S::kExplore;
    case S::kBlocked:  // T10, T11 back to the state the block interrupted; T17 to retract
      return to == S::kExplore || to == S::kScan || to == S::kRetract;
    case S::kRetract: return to == S::kBlocked || to == S::kExited;  // T9, T15
    case S::kExited:
    case S::kAborted: return false;
  }
  return false;
}

}  // namespace adit
