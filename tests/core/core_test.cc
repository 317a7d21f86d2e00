// Core::Step end to end on hand-built frames: a start makes it explore and drive into an
// open corridor; a wall ahead trips the safety reflex; methane makes it retract and reverse;
// abort stops it; a bad frame is rejected, not acted on; the same frames give the same
// outputs twice.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core/core.h"
#include "io/trace_writer.h"
#include "mission/state_chart.h"

namespace adit {
namespace {

constexpr std::uint16_t kLaser = 0;
constexpr std::uint16_t kOdom = 1;
constexpr std::uint16_t kGas = 2;
constexpr std::uint16_t kRearLaser = 3;
constexpr double kPi = 3.14159265358979323846;

SensorTable Sensors(bool rear = false) {
  SensorTable table;
  table.sensors.push_back({kLaser, SensorKind::kLaserHorizontal, "front_horizontal", {1.0, 0, 0.3, 0, 0, 0}});
  if (rear) table.sensors.push_back({kRearLaser, SensorKind::kLaserHorizontal, "rear_horizontal", {-1.0, 0, 0.3, 0, 0, kPi}});
  table.sensors.push_back({kOdom, SensorKind::kOdometry, "odometry", {}});
  table.sensors.push_back({kGas, SensorKind::kGas, "gas", {}});
  return table;
}

// A scan of a straight corridor `half_width_m` wide on each side, open ahead; with an
// optional wall across it `wall_m` ahead of the laser.
LaserScan Corridor(double half_width_m, double wall_m = 0.0) {
  LaserScan scan{kLaser, -kPi / 2, kPi / 180, 80.0f, {}};
  for (int i = 0; i <= 180; ++i) {
    const double a = scan.angle_min_rad + i * scan.angle_increment_rad;
    double r = 80.0;
    if (std::fabs(std::sin(a)) > 1e-9) r = std::min(r, half_width_m / std::fabs(std::sin(a)));
    if (wall_m > 0 && std::cos(a) > 1e-9) r = std::min(r, wall_m / std::cos(a));
    scan.ranges_m.push_back(static_cast<float>(r));
  }
  return scan;
}

// `scan` with a thin post at (x_m, y_m) in the laser frame: the beams through it end there.
LaserScan WithPost(LaserScan scan, double x_m, double y_m) {
  const double bearing = std::atan2(y_m, x_m);
  const int beam = static_cast<int>(std::lround((bearing - scan.angle_min_rad) / scan.angle_increment_rad));
  for (int i = beam - 1; i <= beam + 1; ++i) scan.ranges_m[i] = static_cast<float>(std::hypot(x_m, y_m));
  return scan;
}

struct Run {
  explicit Run(const CoreParams& params = CoreParams{}, bool rear = false) : core(params, Sensors(rear)) {}
  Core core;
  TimeUs t_us = 0;
  StepOutput Step(FrameData data, TimeUs dt_us = 100'000) {
    t_us += dt_us;
    return core.Step(Frame{t_us, std::move(data)});
  }
  // One cycle of sensors: odometry, gas, laser.
  StepOutput Cycle(const LaserScan& scan, double x_m, double ch4_pct = 0.1) {
    Step(Odometry{kOdom, x_m, 0.0, 0.0}, 30'000);
    Step(GasReading{kGas, ch4_pct, 20.9, 0.0}, 30'000);
    return Step(scan, 40'000);
  }
};

}  // namespace

TEST_CASE("idle until the operator starts; then it drives into the open corridor") {
  Run run;
  StepOutput out = run.Cycle(Corridor(2.0), 0.0);
  CHECK(out.state == MissionState::kIdle);
  CHECK(out.command.stop);
  CHECK(out.command.speed_mps == 0.0);
  out = run.Step(OperatorCommand{OperatorAction::kStart});
  REQUIRE(out.changes.size() == 1);
  CHECK(out.changes[0].to == MissionState::kExplore);
  double x_m = 0.0;
  for (int i = 0; i < 40; ++i) out = run.Cycle(Corridor(2.0), x_m += 0.03);
  CHECK(out.state == MissionState::kExplore);
  CHECK_FALSE(out.command.stop);
  CHECK(out.command.speed_mps > 0.1);
  CHECK(std::fabs(out.command.curvature_inv_m) < 0.05);  // straight down the corridor
}

TEST_CASE("a wall inside the stopping envelope cuts the speed to zero") {
  // The gap follower slows and stops for near walls by itself; make it bold so that only
  // the reflex stands between the vehicle and the wall.
  CoreParams params;
  params.gap_follower.stop_range_m = 0.01;
  params.gap_follower.slow_range_m = 0.02;
  Run run(params);
  run.Step(OperatorCommand{OperatorAction::kStart});
  double x_m = 0.0;
  StepOutput out;
  for (int i = 0; i < 40; ++i) out = run.Cycle(Corridor(2.0), x_m += 0.03);
  REQUIRE(out.command.speed_mps > 0.1);
  // A post 0.2 m ahead of the laser, which sits at the front bumper (x = 1 m), and 0.5 m
  // to the left: inside the lane, beside the open way ahead the gap follower steers to.
  bool reflex_event = false;
  for (int i = 0; i < 3; ++i) {
    out = run.Cycle(WithPost(Corridor(2.0), 0.2, 0.5), x_m);
    for (const Event& e : out.events) reflex_event |= e.name == "reflex_stop";
  }
  CHECK(out.command.speed_mps == 0.0);
  CHECK(out.command.stop);
  CHECK(reflex_event);
}

TEST_CASE("methane at the retract level makes it drive back out, backwards") {
  Run run;
  run.Step(OperatorCommand{OperatorAction::kStart});
  double x_m = 0.0;
  for (int i = 0; i < 160; ++i) run.Cycle(Corridor(2.0), x_m += 0.05);  // 8 m in, past the 3 m exit radius
  StepOutput out = run.Cycle(Corridor(2.0), x_m, 1.6);
  CHECK(out.state == MissionState::kRetract);
  for (int i = 0; i < 30; ++i) out = run.Cycle(Corridor(2.0), x_m -= 0.02, 1.6);
  CHECK(out.state == MissionState::kRetract);
  CHECK(out.command.speed_mps < 0.0);
  CHECK_FALSE(out.command.stop);
}

TEST_CASE("the rear laser stops a retract short of a fall behind, and T18 blocks it after 10 s") {
  Run run(CoreParams{}, /*rear=*/true);
  run.Step(OperatorCommand{OperatorAction::kStart});
  double x_m = 0.0;
  LaserScan behind = Corridor(2.0);
  behind.sensor_id = kRearLaser;
  for (int i = 0; i < 160; ++i) {
    run.Cycle(Corridor(2.0), x_m += 0.05);
    run.Step(behind, 1000);
  }
  StepOutput out = run.Cycle(Corridor(2.0), x_m, 1.6);
  REQUIRE(out.state == MissionState::kRetract);
  for (int i = 0; i < 10; ++i) {
    out = run.Cycle(Corridor(2.0), x_m -= 0.02, 1.6);
    run.Step(behind, 1000);
  }
  REQUIRE(out.command.speed_mps < 0.0);  // reversing freely
  // Rock 0.3 m behind the rear laser, across the drift: the reflex stops the retract.
  LaserScan rock = Corridor(2.0, 0.3);
  rock.sensor_id = kRearLaser;
  bool reflex_event = false;
  std::string blocked_reason;
  for (int i = 0; i < 120 && blocked_reason.empty(); ++i) {  // 12 s of 0.1 s cycles
    std::vector<StepOutput> outs;
    outs.push_back(run.Step(Odometry{kOdom, x_m, 0.0, 0.0}, 30'000));
    outs.push_back(run.Step(GasReading{kGas, 1.6, 20.9, 0.0}, 30'000));
    outs.push_back(run.Step(Corridor(2.0), 40'000));
    outs.push_back(run.Step(rock, 1000));
    for (const StepOutput& o : outs) {
      for (const Event& e : o.events) reflex_event |= e.name == "reflex_stop";
      for (const StateChange& c : o.changes) {
        if (c.to == MissionState::kBlocked) blocked_reason = c.reason;
      }
      if (i > 0 && blocked_reason.empty()) CHECK(o.command.speed_mps == 0.0);  // once the rock is seen
    }
    if (i == 50) CHECK(run.core.state() == MissionState::kRetract);  // 5 s: still waiting
  }
  CHECK(reflex_event);
  CHECK(blocked_reason.rfind("retract blocked: the reflex has held the retract for 10.", 0) == 0);
  CHECK(blocked_reason.find("reversing") != std::string::npos);
  CHECK(run.core.state() == MissionState::kBlocked);
  // Without the rear laser the same retract would drive on: the front laser cannot see it.
  Run blind;
  blind.Step(OperatorCommand{OperatorAction::kStart});
  double bx_m = 0.0;
  for (int i = 0; i < 160; ++i) blind.Cycle(Corridor(2.0), bx_m += 0.05);
  blind.Cycle(Corridor(2.0), bx_m, 1.6);
  for (int i = 0; i < 10; ++i) out = blind.Cycle(Corridor(2.0), bx_m -= 0.02, 1.6);
  CHECK(out.command.speed_mps < 0.0);
}

TEST_CASE("abort stops the vehicle for good") {
  Run run;
  run.Step(OperatorCommand{OperatorAction::kStart});
  double x_m = 0.0;
  for (int i = 0; i < 40; ++i) run.Cycle(Corridor(2.0), x_m += 0.03);
  StepOutput out = run.Step(OperatorCommand{OperatorAction::kAbort});
  CHECK(out.state == MissionState::kAborted);
  CHECK(out.command.speed_mps == 0.0);
  out = run.Step(OperatorCommand{OperatorAction::kStart});
  CHECK(out.state == MissionState::kAborted);
  CHECK(out.changes.empty());
}

TEST_CASE("a frame that breaks the rules is rejected with an event and changes nothing") {
  Run run;
  run.Step(OperatorCommand{OperatorAction::kStart});
  LaserScan bad = Corridor(2.0);
  bad.ranges_m[10] = std::numeric_limits<float>::quiet_NaN();
  StepOutput out = run.Step(bad);
  REQUIRE(out.events.size() >= 1);
  CHECK(out.events[0].name == "frame_rejected");
  CHECK(std::isfinite(out.command.speed_mps));
  out = run.Step(LaserScan{7, 0.0, 0.01, 80.0f, {1.0f}});  // unknown sensor
  CHECK(out.events[0].name == "frame_rejected");
}

TEST_CASE("the same frames give the same trace bytes") {
  auto trace_of = [] {
    Run run;
    TraceWriter writer;
    std::string text;
    writer.Append(run.Step(OperatorCommand{OperatorAction::kStart}), &text);
    double x_m = 0.0;
    for (int i = 0; i < 80; ++i) {
      const double half_width_m = 1.5 + 0.5 * std::sin(0.1 * i);
      writer.Append(run.Cycle(Corridor(half_width_m, i > 60 ? 0.3 : 0.0), x_m += 0.02, 0.01 * i), &text);
    }
    return text;
  };
  const std::string first = trace_of();
  CHECK(first.size() > 1000);
  CHECK(first == trace_of());
}

TEST_CASE("the core's clock never goes back, even when sensors interleave out of order") {
  Run run;
  StepOutput a = run.core.Step(Frame{1000, Odometry{kOdom, 0, 0, 0}});
  StepOutput b = run.core.Step(Frame{900, Corridor(2.0)});  // another stream, a bit older
  CHECK(a.time_us == 1000);
  CHECK(b.time_us == 1000);
}

}  // namespace adit

namespace adit {

TEST_CASE("with SLAM on, every horizontal scan yields a pose estimate that follows the motion") {
  CoreParams params;
  params.slam_enabled = true;
  Run run(params);
  run.Step(OperatorCommand{OperatorAction::kStart});
  // A room-like scan: corridor walls plus an end wall 20 m ahead, seen as the vehicle
  // advances 1 m along x; the end wall pins the along-corridor position.
  StepOutput out;
  double x_m = 0.0;
  for (int i = 0; i < 50; ++i) {
    out = run.Cycle(Corridor(2.0, 20.0 - x_m), x_m);
    REQUIRE(out.pose.has_value());
    x_m += 0.02;
  }
  CHECK(out.pose->x_m == Approx(x_m - 0.02).margin(0.05));
  CHECK(std::fabs(out.pose->y_m) < 0.05);
  CHECK(std::fabs(out.pose->yaw_rad) < 0.02);
  StepOutput odometry_step = run.Step(Odometry{kOdom, x_m, 0.0, 0.0});
  CHECK_FALSE(odometry_step.pose.has_value());  // only scans carry a new estimate
}

}  // namespace adit
