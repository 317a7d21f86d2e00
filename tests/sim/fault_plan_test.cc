// Tests sim/fault_plan.h: each fault changes exactly the frames inside its window (loss,
// stuck, dust, jitter), odometry bias sums over windows, operator commands come out at
// their times, and bad plans are rejected with the list and index named.
#include "sim/fault_plan.h"

#include <catch2/catch.hpp>
#include <cmath>

namespace adit::sim {
namespace {

Frame Scan(TimeUs t, std::uint16_t id, float value) {
  LaserScan scan;
  scan.sensor_id = id;
  scan.range_max_m = 80.0f;
  scan.ranges_m.assign(181, value);
  return Frame{t, scan};
}

float FirstRange(const Frame& f) { return std::get<LaserScan>(f.data).ranges_m[0]; }

TEST_CASE("Dropouts and losses remove only the frames inside their windows", "[fault_plan]") {
  FaultPlan plan;
  plan.laser_dropouts.push_back({1, {100, 200}});
  plan.odometry_losses.push_back({kAllSensors, {0, 50}});
  plan.gas_losses.push_back({6, {10, 20}});
  REQUIRE(plan.IsValid(nullptr));
  FaultInjector faults(plan);
  Rng rng(1);
  CHECK(faults.Apply(Scan(99, 1, 5), rng).has_value());
  CHECK_FALSE(faults.Apply(Scan(100, 1, 5), rng).has_value());
  CHECK_FALSE(faults.Apply(Scan(199, 1, 5), rng).has_value());
  CHECK(faults.Apply(Scan(200, 1, 5), rng).has_value());   // half-open window
  CHECK(faults.Apply(Scan(150, 2, 5), rng).has_value());   // another laser
  CHECK_FALSE(faults.Apply(Frame{10, Odometry{5, 1, 2, 3}}, rng).has_value());
  CHECK(faults.Apply(Frame{60, Odometry{5, 1, 2, 3}}, rng).has_value());
  CHECK_FALSE(faults.Apply(Frame{15, GasReading{6}}, rng).has_value());
  CHECK(faults.Apply(Frame{25, GasReading{6}}, rng).has_value());
}

TEST_CASE("A stuck sensor repeats its last frame from before the window", "[fault_plan]") {
  FaultPlan plan;
  plan.stuck.push_back({1, {100, 200}});
  FaultInjector faults(plan);
  Rng rng(1);
  CHECK(FirstRange(*faults.Apply(Scan(90, 1, 3.0f), rng)) == 3.0f);
  const std::optional<Frame> stuck = faults.Apply(Scan(120, 1, 7.0f), rng);
  REQUIRE(stuck);
  CHECK(stuck->time_us == 120);  // new time, old data
  CHECK(FirstRange(*stuck) == 3.0f);
  CHECK(FirstRange(*faults.Apply(Scan(130, 1, 8.0f), rng)) == 3.0f);
  CHECK(FirstRange(*faults.Apply(Scan(200, 1, 9.0f), rng)) == 9.0f);
}

TEST_CASE("Dust turns the given fraction of beams into max-range returns", "[fault_plan]") {
  FaultPlan plan;
  plan.dust.push_back({kAllSensors, {0, 1000}, 0.25});
  FaultInjector faults(plan);
  Rng rng(3);
  int saturated = 0, total = 0;
  for (TimeUs t = 0; t < 1000; t += 10) {
    const LaserScan scan = std::get<LaserScan>(faults.Apply(Scan(t, 1, 4.0f), rng)->data);
    for (float r : scan.ranges_m) {
      REQUIRE((r == 4.0f || r == 80.0f));
      saturated += r == 80.0f;
      ++total;
    }
  }
  CHECK(std::abs(saturated / double(total) - 0.25) < 0.01);  // 18100 beams: sd 0.0032
  CHECK(FirstRange(*faults.Apply(Scan(1000, 1, 4.0f), rng)) == 4.0f);
}

TEST_CASE("Time jitter moves stamps by at most max_us and odometry bias sums", "[fault_plan]") {
  FaultPlan plan;
  plan.jitter.push_back({1, {0, 1000000}, 3000.0, 5000});
  plan.odometry_biases.push_back({{0, 100}, {0.05, 0.0}});
  plan.odometry_biases.push_back({{50, 150}, {0.01, 0.002}});
  FaultInjector faults(plan);
  Rng rng(4);
  int moved = 0;
  for (TimeUs t = 100000; t < 200000; t += 1000) {
    const TimeUs out = faults.Apply(Scan(t, 1, 1.0f), rng)->time_us;
    CHECK(std::abs(out - t) <= 5000);
    moved += out != t;
  }
  CHECK(moved > 90);
  CHECK(faults.Apply(Scan(100000, 2, 1.0f), rng)->time_us == 100000);  // another sensor
  CHECK(faults.BiasAt(10).scale == Approx(0.05));
  CHECK(faults.BiasAt(60).scale == Approx(0.06));
  CHECK(faults.BiasAt(60).yaw_rad_per_m == Approx(0.002));
  CHECK(faults.BiasAt(150).scale == 0.0);
}

TEST_CASE("Operator commands come out at their times", "[fault_plan]") {
  FaultPlan plan;
  plan.operator_events = {{1000, OperatorAction::kStart}, {5000, OperatorAction::kAbort}};
  FaultInjector faults(plan);
  const std::vector<Frame> first = faults.OperatorFrames(0, 1001);
  REQUIRE(first.size() == 1);
  CHECK(first[0].time_us == 1000);
  CHECK(std::get<OperatorCommand>(first[0].data).action == OperatorAction::kStart);
  CHECK(faults.OperatorFrames(1001, 5000).empty());
  CHECK(faults.OperatorFrames(5000, 6000).size() == 1);
}

TEST_CASE("Bad fault plans name the list and the index", "[fault_plan]") {
  std::string why;
  FaultPlan plan;
  plan.dust.push_back({1, {0, 10}, 0.5});
  plan.dust.push_back({1, {0, 10}, 1.5});
  CHECK_FALSE(plan.IsValid(&why));
  CHECK(why == "dust[1]: beam_fraction must be in [0, 1]");
  FaultPlan empty_window;
  empty_window.stuck.push_back({1, {10, 10}});
  CHECK_FALSE(empty_window.IsValid(&why));
  CHECK(why == "stuck[0]: window must have 0 <= begin_us < end_us");
  FaultPlan unsorted;
  unsorted.operator_events = {{5, OperatorAction::kStart}, {1, OperatorAction::kAbort}};
  CHECK_FALSE(unsorted.IsValid(&why));
  CHECK(why == "operator_events[1]: events must be in time order");
}

}  // namespace
}  // namespace adit::sim
