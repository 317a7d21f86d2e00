// The CARMEN time policy (import/carmen_time.h) on hand-made timestamp sequences: a good
// clock is kept as it is; unset, garbage, out-of-order and spiking timestamps are repaired
// to the previous good time; a clock that is mostly unset or quantised gives way to line
// order. Each case checks times, repair flags and the chosen source.
#include <catch2/catch.hpp>

#include <vector>

#include "import/carmen_time.h"

namespace adit {
namespace {

// Lines numbered 1, 2, ... with the given ipc timestamps.
std::vector<CarmenTimedLine> Lines(const std::vector<double>& times_s) {
  std::vector<CarmenTimedLine> lines;
  for (std::size_t i = 0; i < times_s.size(); ++i) lines.push_back({static_cast<std::int64_t>(i + 1), times_s[i]});
  return lines;
}

TEST_CASE("a good clock is kept as it is", "[carmen_time]") {
  const CarmenTimePlan plan = PlanCarmenTimes(Lines({1.0, 1.5, 1.5, 2.25, 1134864629.895182}));
  CHECK(plan.source == TimeSource::kRecorded);
  CHECK(plan.time_us == std::vector<TimeUs>{1000000, 1500000, 1500000, 2250000, 1134864629895182});
  CHECK(plan.repairs == 0);
  CHECK(plan.repaired == std::vector<bool>(5, false));
  CHECK(plan.kept == 5);
  CHECK(plan.distinct == 4);
}

TEST_CASE("an unset (zero) echo line takes the time before it", "[carmen_time]") {
  // The pattern of the Radish corrected logs: ODOM t, FLASER t, ODOM 0.
  const CarmenTimePlan plan = PlanCarmenTimes(Lines({10.0, 10.2, 10.2, 0.0, 10.4, 10.6}));
  CHECK(plan.source == TimeSource::kRecorded);
  CHECK(plan.time_us == std::vector<TimeUs>{10000000, 10200000, 10200000, 10200000, 10400000, 10600000});
  CHECK(plan.repaired == std::vector<bool>{false, false, false, true, false, false});
  CHECK(plan.repairs == 1);
}

TEST_CASE("a step back in time is repaired, not sorted to the front", "[carmen_time]") {
  const CarmenTimePlan plan = PlanCarmenTimes(Lines({4.0, 4.2, 3.9, 4.4, 4.6}));
  CHECK(plan.time_us == std::vector<TimeUs>{4000000, 4200000, 4200000, 4400000, 4600000});
  CHECK(plan.repairs == 1);
  CHECK(plan.repaired[2]);
}

TEST_CASE("of two lines that disagree equally, the later keeps its time", "[carmen_time]") {
  // intel-corrected.log.gz lines 30-33: 4.8909 is 0.4 s after the line before, 4.88503 is
  // on the 0.2 s beat; either could be dropped, and dropping the earlier keeps the beat.
  const CarmenTimePlan plan = PlanCarmenTimes(Lines({4.48461, 4.8909, 4.88503, 5.08746}));
  CHECK(plan.time_us == std::vector<TimeUs>{4484610, 4484610, 4885030, 5087460});
  CHECK(plan.repaired == std::vector<bool>{false, true, false, false});
}

TEST_CASE("a forward spike does not drag the rest of the log with it", "[carmen_time]") {
  // Clamping to the running maximum would put every later line at 3e9 s.
  const CarmenTimePlan plan = PlanCarmenTimes(Lines({1.0, 2.0, 3.0e9, 3.0, 4.0, 5.0}));
  CHECK(plan.time_us == std::vector<TimeUs>{1000000, 2000000, 2000000, 3000000, 4000000, 5000000});
  CHECK(plan.repaired == std::vector<bool>{false, false, true, false, false, false});
}

TEST_CASE("negative, tiny-garbage and wrapped times are repaired", "[carmen_time]") {
  // 4.29497e9 is the wrapped value of infinite-corridor; 3.44e-86 is garbage from orebro.
  const CarmenTimePlan plan = PlanCarmenTimes(Lines({-0.5, 1.0, 4.29497e9, 2.0, 3.44361e-86, 3.0, 4.0, 5.0}));
  CHECK(plan.source == TimeSource::kRecorded);
  CHECK(plan.time_us == std::vector<TimeUs>{1000000, 1000000, 1000000, 2000000, 2000000, 3000000, 4000000, 5000000});
  CHECK(plan.repairs == 3);
  CHECK(plan.repaired[0]);  // before the first good time: takes the first good time
}

TEST_CASE("a mostly unset clock gives line order", "[carmen_time]") {
  const std::vector<CarmenTimedLine> lines = {{3, 0.0}, {5, 0.0}, {6, 6.979}, {9, 0.0}, {10, 1.961}};
  const CarmenTimePlan plan = PlanCarmenTimes(lines);
  CHECK(plan.source == TimeSource::kLineOrder);
  CHECK(plan.time_us == std::vector<TimeUs>{3000, 5000, 6000, 9000, 10000});
  CHECK(plan.repairs == 5);
  CHECK(plan.repaired == std::vector<bool>(5, true));
}

TEST_CASE("a quantised clock gives line order", "[carmen_time]") {
  // %g with 6 significant digits: an epoch time has a resolution of 10 s.
  std::vector<double> times(30, 1.13486e9);
  for (std::size_t i = 20; i < times.size(); ++i) times[i] = 1.13487e9;
  const CarmenTimePlan plan = PlanCarmenTimes(Lines(times));
  CHECK(plan.kept == 30);
  CHECK(plan.distinct == 2);
  CHECK(plan.source == TimeSource::kLineOrder);
  CHECK(plan.time_us.front() == 1000);
  CHECK(plan.time_us.back() == 30000);
}

TEST_CASE("ten lines per tick is still a clock, eleven is not", "[carmen_time]") {
  std::vector<double> ten, eleven;
  for (int tick = 1; tick <= 3; ++tick) {
    for (int k = 0; k < 10; ++k) ten.push_back(tick);
    for (int k = 0; k < 11; ++k) eleven.push_back(tick);
  }
  CHECK(PlanCarmenTimes(Lines(ten)).source == TimeSource::kRecorded);
  CHECK(PlanCarmenTimes(Lines(eleven)).source == TimeSource::kLineOrder);
}

TEST_CASE("no lines give an empty plan", "[carmen_time]") {
  const CarmenTimePlan plan = PlanCarmenTimes({});
  CHECK(plan.time_us.empty());
  CHECK(plan.repairs == 0);
  CHECK(plan.source == TimeSource::kRecorded);
}

}  // namespace
}  // namespace adit
