#include "run/expectations.h"

#include <cmath>

#include "base/reason_text.h"

namespace adit::run {
namespace {

std::string At(const Pose2& p) { return "(" + Fixed2(p.x_m) + ", " + Fixed2(p.y_m) + ")"; }

double DistanceBetween(const Pose2& a, const Pose2& b) { return std::hypot(a.x_m - b.x_m, a.y_m - b.y_m); }

// state_reached: the first entry into the state, judged against the time and distance bounds.
void JudgeStateReached(const Expectation& x, const RunFacts& f, ExpectationResult* r) {
  r->expected = std::string("reach ") + MissionStateName(x.state);
  if (x.by_us) r->expected += " by " + Seconds2(*x.by_us) + " s";
  if (x.driven_m_min) r->expected += ", having driven >= " + Fixed2(*x.driven_m_min) + " m";
  if (x.driven_m_max) r->expected += ", having driven <= " + Fixed2(*x.driven_m_max) + " m";
  const StateEntry* entry = nullptr;
  for (const StateEntry& e : f.changes) {
    if (e.to == x.state) {
      entry = &e;
      break;
    }
  }
  if (entry == nullptr) {
    r->pass = false;
    r->measured = std::string("never reached ") + MissionStateName(x.state) + "; run ended " + f.outcome + " at " +
                  Seconds2(f.end_us) + " s after " + Fixed2(f.driven_m) + " m in " + MissionStateName(f.final_state);
    return;
  }
  r->value = entry->driven_m;
  r->measured = std::string("reached ") + MissionStateName(x.state) + " at " + Seconds2(entry->time_us) +
                " s, driven " + Fixed2(entry->driven_m) + " m, at " + At(entry->T_world_base) + ": " + entry->reason;
  r->pass = (!x.by_us || entry->time_us <= *x.by_us) && (!x.driven_m_min || entry->driven_m >= *x.driven_m_min) &&
            (!x.driven_m_max || entry->driven_m <= *x.driven_m_max);
}

void JudgeExited(const Expectation& x, const RunFacts& f, ExpectationResult* r) {
  const double distance_m = DistanceBetween(f.T_world_start, f.T_world_end);
  r->expected = "end exited within " + Fixed2(x.value) + " m of the start";
  r->value = distance_m;
  r->measured = std::string("ended ") + MissionStateName(f.final_state) + " (" + f.outcome + ") " + Fixed2(distance_m) +
                " m from the start at " + At(f.T_world_end);
  r->pass = f.final_state == MissionState::kExited && distance_m <= x.value;
}

}  // namespace

ExpectationResult Evaluate(const Expectation& x, const RunFacts& f) {
  ExpectationResult r;
  r.id = x.id;
  r.requirement = x.requirement;
  r.kind = ExpectationKindName(x.kind);
  switch (x.kind) {
    case ExpectationKind::kStateReached: JudgeStateReached(x, f, &r); break;
    case ExpectationKind::kFinalState:
      r.expected = std::string("end in ") + MissionStateName(x.state);
      r.measured = std::string("ended in ") + MissionStateName(f.final_state) + " (" + f.outcome + ") at " +
                   Seconds2(f.end_us) + " s";
      r.pass = f.final_state == x.state;
      break;
    case ExpectationKind::kStateNever: {
      r.expected = std::string("never enter ") + MissionStateName(x.state);
      r.pass = true;
      r.measured = std::string("never entered ") + MissionStateName(x.state);
      for (const StateEntry& e : f.changes) {
        if (e.to != x.state) continue;
        r.pass = false;
        r.measured = std::string("entered ") + MissionStateName(x.state) + " at " + Seconds2(e.time_us) + " s: " + e.reason;
        break;
      }
      break;
    }
    case ExpectationKind::kNeverCollided:
      r.expected = "never collide";
      r.pass = !f.collided;
      r.measured = f.collided ? "collided at " + Seconds2(f.collision_us) + " s: " + f.collision_what : "no collision";
      break;
    case ExpectationKind::kExitedNearStart: JudgeExited(x, f, &r); break;
    case ExpectationKind::kRailsPctMax: {
      const double pct = f.driven_m > 0.0 ? 100.0 * f.rails_distance_m / f.driven_m : 0.0;
      r.expected = "wheels on rails for <= " + Fixed2(x.value) + " % of the distance";
      r.value = pct;
      r.measured = Fixed2(pct) + " % (" + Fixed2(f.rails_distance_m) + " of " + Fixed2(f.driven_m) + " m, " +
                   std::to_string(f.rail_contacts) + " wheel contacts)";
      r.pass = pct <= x.value;
      break;
    }
    case ExpectationKind::kDrivenMin:
      r.expected = "drive >= " + Fixed2(x.value) + " m";
      r.value = f.driven_m;
      r.measured = "drove " + Fixed2(f.driven_m) + " m (" + f.outcome + ")";
      r.pass = f.driven_m >= x.value;
      break;
  }
  return r;
}

std::vector<ExpectationResult> EvaluateAll(const std::vector<Expectation>& expectations, const RunFacts& facts) {
  std::vector<ExpectationResult> results;
  for (const Expectation& x : expectations) results.push_back(Evaluate(x, facts));
  return results;
}

}  // namespace adit::run
