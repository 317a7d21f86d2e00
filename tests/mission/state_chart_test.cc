// Tests of the chart itself (mission/state_chart.h): the allowed-transition table against a
// hand-written matrix of docs/state-chart.md, and an exhaustive search showing that every
// sequence of up to five operator/sensor events makes only changes the chart lists, with
// the transition id that belongs to that (from, to) pair -- and that the search reaches
// every one of T1..T18, so the check is not vacuous.
#include <catch2/catch.hpp>

#include <array>
#include <functional>
#include <set>
#include <utility>

#include "mission/state_chart.h"
#include "mission/supervisor.h"
#include "supervisor_harness.h"

namespace adit {
namespace {

using testing::Harness;
using testing::StepRecord;
using S = MissionState;
using T = TransitionId;

constexpr std::array<S, 7> kStates = {S::kIdle,    S::kExplore, S::kScan,   S::kBlocked,
                                      S::kRetract, S::kExited,  S::kAborted};

TEST_CASE("IsAllowedTransition matches the chart's matrix") {
  // Rows: from; columns: to, in kStates order. 1 = a transition of the chart.
  const int kMatrix[7][7] = {
      // idle expl scan blkd retr exit abrt
      {0, 1, 0, 0, 0, 0, 1},  // idle:    T1, T2/T3
      {0, 0, 1, 1, 1, 0, 1},  // explore: T12, T9/T16, T4-T8, T2/T3
      {0, 1, 0, 1, 1, 0, 1},  // scan:    T13/T14, T9, T4-T8, T2/T3
      {0, 1, 1, 0, 1, 0, 1},  // blocked: T10/T11 (to the resume state), T17, T2/T3
      {0, 0, 0, 1, 0, 1, 1},  // retract: T9/T18, T15, T2/T3
      {0, 0, 0, 0, 0, 0, 0},  // exited:  terminal
      {0, 0, 0, 0, 0, 0, 0},  // aborted: terminal
  };
  for (int from = 0; from < 7; ++from) {
    for (int to = 0; to < 7; ++to) {
      INFO(MissionStateName(kStates[from]) << " -> " << MissionStateName(kStates[to]));
      CHECK(IsAllowedTransition(kStates[from], kStates[to]) == (kMatrix[from][to] == 1));
    }
  }
}

TEST_CASE("Only explore and retract allow motion; exited and aborted are terminal") {
  for (S state : kStates) {
    INFO(MissionStateName(state));
    CHECK(StateAllowsMotion(state) == (state == S::kExplore || state == S::kRetract));
    CHECK(IsTerminal(state) == (state == S::kExited || state == S::kAborted));
  }
}

TEST_CASE("Transition ids are spelled T1..T18") {
  for (int i = 1; i <= kTransitionCount; ++i) {
    CHECK(TransitionIdName(static_cast<T>(i)) == "T" + std::to_string(i));
  }
}

// The (from, to) pairs each transition id may produce (docs/state-chart.md).
bool PairBelongsTo(T id, S from, S to) {
  const bool exploring = from == S::kExplore || from == S::kScan;
  const bool live = from != S::kIdle && from != S::kExited && from != S::kAborted;
  switch (id) {
    case T::kT1Start: return from == S::kIdle && to == S::kExplore;
    case T::kT2OperatorAbort:
    case T::kT3MethaneAbort: return (live || from == S::kIdle) && to == S::kAborted;
    case T::kT4MethaneRetract:
    case T::kT5GasTimeout:
    case T::kT6TimeBudget:
    case T::kT7DistanceBudget:
    case T::kT8OperatorReturn: return exploring && to == S::kRetract;
    case T::kT9LaserTimeout: return (exploring || from == S::kRetract) && to == S::kBlocked;
    case T::kT10LaserBack:
    case T::kT11OperatorResume:
      return from == S::kBlocked && (to == S::kExplore || to == S::kScan || to == S::kRetract);
    case T::kT12ScanDue: return from == S::kExplore && to == S::kScan;
    case T::kT13ScanComplete:
    case T::kT14ScanTimeout: return from == S::kScan && to == S::kExplore;
    case T::kT15Exit: return from == S::kRetract && to == S::kExited;
    case T::kT16NoPathAhead: return from == S::kExplore && to == S::kBlocked;
    case T::kT17DriveOut: return from == S::kBlocked && to == S::kRetract;
    case T::kT18RetractBlocked: return from == S::kRetract && to == S::kBlocked;
  }
  return false;
}

using Action = std::function<void(Harness&)>;

std::vector<Action> Alphabet() {
  return {
      [](Harness& h) { h.Operator(OperatorAction::kStart); },
      [](Harness& h) { h.Operator(OperatorAction::kAbort); },
      [](Harness& h) { h.Operator(OperatorAction::kResume); },
      [](Harness& h) { h.Operator(OperatorAction::kReturn); },
      [](Harness& h) { h.Gas(0.2, 100'000); },
      [](Harness& h) { h.Gas(1.6, 100'000); },
      [](Harness& h) { h.Gas(2.1, 100'000); },
      [](Harness& h) { h.Laser(100'000); },
      [](Harness& h) { h.Tick(1'500'000); },    // the laser watchdog trips
      [](Harness& h) { h.Tick(6'000'000); },    // both watchdogs trip
      [](Harness& h) { h.Drive(6.0); },         // a scan is due; far from the start
      [](Harness& h) {                          // back to the start
        h.odometer_m() += 6.0;
        h.pose().x_m = 10.0;
        h.Alive(100'000);
      },
      [](Harness& h) {  // a short, complete tilt sweep
        h.Tilt(h.params().tilt_rad_min);
        h.Tilt(h.params().tilt_rad_max);
      },
      [](Harness& h) { h.Alive(10'000'000); },  // time passes, sensors healthy
      [](Harness& h) { h.PlanFails("no goal reachable"); },  // T16 (in explore)
      [](Harness& h) { h.WantPath("path end reached"); },    // T12 without the distance
      [](Harness& h) { h.RetractBlocked("reflex held 10 s"); },  // T18 (in retract)
  };
}

struct Search {
  std::vector<Action> alphabet = Alphabet();
  std::set<T> seen;
  long steps = 0;
  long failures = 0;

  // One step's output must chain from the state before to the state after through pairs
  // the chart allows, each with its own transition id.
  void Check(const StepRecord& record) {
    ++steps;
    const SupervisorOutput& out = record.out;
    bool ok = out.changes.size() == out.transition_ids.size();
    S at = record.before;
    for (std::size_t i = 0; ok && i < out.changes.size(); ++i) {
      const StateChange& change = out.changes[i];
      ok = change.from == at && IsAllowedTransition(change.from, change.to) &&
           PairBelongsTo(out.transition_ids[i], change.from, change.to) && !change.reason.empty();
      seen.insert(out.transition_ids[i]);
      at = change.to;
    }
    ok = ok && at == record.after && out.tilt_scan_request == (record.after == S::kScan);
    if (IsTerminal(record.before)) ok = ok && out.changes.empty();
    if (!ok) ++failures;
  }

  void Run(const Harness& h, int depth) {
    if (depth == 0) return;
    for (const Action& action : alphabet) {
      Harness next = h;
      action(next);
      for (const StepRecord& record : next.records()) Check(record);
      next.records().clear();
      Run(next, depth - 1);
    }
  }
};

TEST_CASE("Every sequence of up to five events makes only changes the chart lists") {
  SupervisorParams params;
  params.mission_time_us_max = 25 * kUsPerSecond;
  params.mission_distance_m_max = 14.0;
  params.tilt_frames_min = 2;
  params.scan_timeout_us = 8 * kUsPerSecond;
  params.laser_resume_frames = 2;
  Harness h(params);
  h.set_record(true);
  Search search;
  search.Run(h, 5);
  INFO("steps checked: " << search.steps);
  CHECK(search.steps > 500'000);
  CHECK(search.failures == 0);
  for (int i = 1; i <= kTransitionCount; ++i) {
    INFO("never reached: " << TransitionIdName(static_cast<T>(i)));
    CHECK(search.seen.count(static_cast<T>(i)) == 1);
  }
}

}  // namespace
}  // namespace adit
