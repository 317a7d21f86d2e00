// The time policy for CARMEN logs (docs/import.md, "Time"). Each frame line carries an
// ipc_timestamp; real logs break it in several ways: "corrected" logs re-written with %g
// hold 0 (unset), tiny garbage (3.4e-86), negative values, times quantised to 10 s, and a
// wrapped 4.29e9; odometry echo lines go back in time. Steps:
//   1. A timestamp is valid if 0 < t < 4e9 s (1970 .. 2096; 0 is "unset").
//   2. Keep the longest run of valid timestamps that is non-decreasing in line order
//      (longest non-decreasing subsequence: CARMEN's logger writes lines in arrival order,
//      so line order is the truth for order, and the largest set of timestamps that agree
//      with it is the truth for time).
//   3. The clock says too little if fewer than half of the lines are kept (mostly zero,
//      garbage or wrapped) or if the kept lines share so few distinct times that more than
//      10 lines fall on one tick on average (%g-quantised epochs: one tick per 10 s). Then
//      use line order, time_us = line number * 1000, for every line. Measured on the logs
//      of shared/data, good clocks have 1 to 3 lines per tick and quantised ones 100s.
//   4. Otherwise every line not kept takes the time of the kept line before it (or, before
//      the first kept line, of the first kept line) and counts as one repair.
// The result is non-decreasing in line order, so per-sensor order holds by construction.
#pragma once

#include <cstdint>
#include <vector>

#include "base/time.h"
#include "import/imported_log.h"

namespace adit {

constexpr double kCarmenMaxValidTimeS = 4.0e9;      // step 1: later than 2096 is not a real clock
constexpr TimeUs kCarmenLineOrderUsPerLine = 1000;  // step 3: time_us / 1000 gives the line back
constexpr std::int64_t kCarmenMaxLinesPerTick = 10;  // step 3: coarser than this is quantised

struct CarmenTimedLine {
  std::int64_t line = 0;    // 1-based line number
  double ipc_time_s = 0.0;  // as written; finite
};

struct CarmenTimePlan {
  std::vector<TimeUs> time_us;   // one per input line, non-decreasing
  std::vector<bool> repaired;    // one per input line: its time is not its own timestamp
  std::int64_t repairs = 0;      // lines repaired
  std::int64_t kept = 0;         // lines in the run of step 2
  std::int64_t distinct = 0;     // distinct times among them (step 3)
  TimeSource source = TimeSource::kRecorded;
};

// `lines` in file order.
CarmenTimePlan PlanCarmenTimes(const std::vector<CarmenTimedLine>& lines);

}  // namespace adit
