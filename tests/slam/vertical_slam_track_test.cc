// Vertical SLAM over a whole log (slam/vertical_slam_track.h) and its wiring into `adit map`:
// a simulated 40 m, 5 % ramp log (horizontal and vertical lasers, wheel odometry; built in
// code by vertical_slam_sim.h, nothing read from ../shared) is written as a frame log and
// mapped by the real `adit map` binary; its elevation.csv must climb with the simulator's
// truth and its summary must say the pose came from vertical SLAM. With the vertical laser
// left out of the same log the products are flat (z = 0), so the climb check fails if the
// wiring breaks. Also: TrackVertical's errors and TrackPoseAt's interpolation.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "io/frame_log_writer.h"
#include "sim/random.h"
#include "sim/sensors.h"
#include "slam/vertical_slam_track.h"
#include "vertical_slam_sim.h"

namespace adit::slam {
namespace {

constexpr std::uint16_t kHorizontalId = 0, kVerticalId = 1, kUpwardId = 2, kOdometryId = 4;  // 0, 1: Sense()'s
constexpr TimeUs kPeriodUs = 13333;                                          // 75 Hz

SensorTable RampSensors(bool with_vertical) {
  SensorTable table;
  table.sensors.push_back({kHorizontalId, SensorKind::kLaserHorizontal, "horizontal",
                           sim::DefaultMount(SensorKind::kLaserHorizontal)});
  if (with_vertical) {
    table.sensors.push_back({kVerticalId, SensorKind::kLaserVertical, "vertical",
                             sim::DefaultMount(SensorKind::kLaserVertical)});
  }
  table.sensors.push_back({kUpwardId, SensorKind::kLaserUpward, "upward", sim::DefaultMount(SensorKind::kLaserUpward)});
  table.sensors.push_back({kOdometryId, SensorKind::kOdometry, "odometry", MountPose{}});
  return table;
}

// Drives the ramp's centreline from x = -5 m to x_to_m at 1 m/s (75 Hz), as log frames.
std::vector<Frame> RampFrames(const sim::World& world, double x_to_m, bool with_vertical, std::uint64_t seed) {
  sim::LaserParams laser;
  sim::Rng rng(seed);
  sim::OdometryModel odometry(sim::OdometryParams{}, kOdometryId);
  std::vector<Frame> frames;
  Pose2 previous{-5.0, 0.0, 0.0};
  for (std::int64_t k = 0;; ++k) {
    const Pose2 plan{-5.0 + static_cast<double>(k) * 1.0 * 1e-6 * static_cast<double>(kPeriodUs), 0.0, 0.0};
    if (plan.x_m > x_to_m) break;
    const vs_testing::Reading r = vs_testing::Sense(world, plan, laser, rng);
    const TimeUs t = 1000000 + k * kPeriodUs;
    frames.push_back({t, odometry.Update(previous, plan, sim::OdometryBias{}, rng)});
    frames.push_back({t, r.horizontal});
    if (with_vertical) frames.push_back({t, r.vertical});
    const MountPose up = sim::DefaultMount(SensorKind::kLaserUpward);
    frames.push_back({t, sim::SimulateScan(world, r.T_world_base * sim::MountToIsometry(up), laser, kUpwardId, rng)});
    previous = plan;
  }
  return frames;
}

void WriteLog(const std::string& path, const SensorTable& sensors, const std::vector<Frame>& frames) {
  Outcome<std::unique_ptr<FrameLogWriter>> writer =
      FrameLogWriter::Create(path, sensors, FrameLogWriterOptions{false, false});
  REQUIRE(writer.ok());
  for (const Frame& f : frames) REQUIRE_FALSE(writer.value()->Append(f).has_value());
  REQUIRE_FALSE(writer.value()->Close().has_value());
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

struct ElevationRow {
  double distance_m, x_m, y_m, z_m;
};

std::vector<ElevationRow> ParseElevation(const std::string& csv) {
  std::vector<ElevationRow> rows;
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    ElevationRow row{};
    char c = 0;
    std::istringstream fields(line);
    fields >> row.distance_m >> c >> row.x_m >> c >> row.y_m >> c >> row.z_m;
    if (fields) rows.push_back(row);
  }
  return rows;
}

// The ramp's floor height under plan x (RampSpec: level before 0, grade to grade_m, level after).
double FloorZ(const vs_testing::RampSpec& spec, double x_m) {
  return spec.grade * std::clamp(x_m, 0.0, spec.grade_m);
}

std::string MapLog(const std::string& name, bool with_vertical, const vs_testing::RampSpec& spec) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("adit_vertical_slam_track_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const sim::World world = vs_testing::RampWorld(spec);
  WriteLog((dir / "ramp.log").string(), RampSensors(with_vertical),
           RampFrames(world, spec.grade_m + 5.0, with_vertical, 3));
  const std::string command = std::string(ADIT_BINARY) + " map " + (dir / "ramp.log").string() + " --out " +
                              (dir / "out").string() + " --no-grid --quiet > " + (dir / "stdout.txt").string();
  REQUIRE(std::system(command.c_str()) == 0);
  return (dir / "out").string();
}

TEST_CASE("adit map places the 3-D products of a ramp log with vertical SLAM's height") {
  vs_testing::RampSpec spec;
  spec.grade_m = 40.0;  // 2 m of climb
  const std::string out = MapLog("with_vertical", true, spec);
  const std::string summary = ReadText(out + "/summary.json");
  CHECK(summary.find("\"pose_source\":\"vertical SLAM") != std::string::npos);
  CHECK(summary.find("forward distance from odometry") != std::string::npos);
  const std::vector<ElevationRow> rows = ParseElevation(ReadText(out + "/elevation.csv"));
  REQUIRE(rows.size() >= 45);  // 50 m driven, a row every metre
  double worst_m = 0.0;
  for (const ElevationRow& row : rows) {
    // Plan x of the row: the estimate starts at the 2-D estimate's origin (x = 0 there), and the
    // vehicle started at x = -5 m.
    worst_m = std::max(worst_m, std::abs(row.z_m - FloorZ(spec, row.x_m - 5.0)));
  }
  INFO("largest elevation error " << worst_m << " m");
  CHECK(rows.back().z_m == Approx(2.0).margin(0.1));  // the top of the grade
  CHECK(worst_m <= 0.1);
}

TEST_CASE("adit map without a vertical laser keeps the 3-D products at z = 0") {
  vs_testing::RampSpec spec;
  spec.grade_m = 10.0;
  const std::string out = MapLog("without_vertical", false, spec);
  CHECK(ReadText(out + "/summary.json").find("\"pose_source\":\"slam2d, z = 0, level (no vertical laser)") !=
        std::string::npos);
  const std::vector<ElevationRow> rows = ParseElevation(ReadText(out + "/elevation.csv"));
  REQUIRE(rows.size() >= 3);
  for (const ElevationRow& row : rows) CHECK(row.z_m == 0.0);
}

TEST_CASE("TrackVertical names what is missing") {
  const SensorTable sensors = RampSensors(false);
  const std::vector<Frame> frames;
  const std::vector<StampedPose> horizontal{{0, Pose2{}}};
  VerticalTrackInput input;
  input.sensors = &sensors;
  input.frames = &frames;
  input.horizontal = &horizontal;
  input.vertical_laser_id = kVerticalId;
  Outcome<VerticalTrack> track = TrackVertical(input);
  REQUIRE_FALSE(track.ok());
  CHECK(track.error().message.find("not a vertical laser") != std::string::npos);

  const SensorTable with = RampSensors(true);
  const std::vector<StampedPose> empty;
  input.sensors = &with;
  input.horizontal = &empty;
  track = TrackVertical(input);
  REQUIRE_FALSE(track.ok());
  CHECK(track.error().message.find("horizontal estimate is empty") != std::string::npos);
}

TEST_CASE("TrackPoseAt interpolates between poses and clamps at the ends") {
  const std::vector<StampedPose3> track{{100, Pose3{0.0, 0.0, 0.0, 3.1, 0.0}},
                                        {200, Pose3{1.0, 2.0, 0.5, -3.1, -0.04}}};
  const Pose3 mid = FromIsometry(TrackPoseAt(track, 150));
  CHECK(mid.x_m == Approx(0.5));
  CHECK(mid.y_m == Approx(1.0));
  CHECK(mid.z_m == Approx(0.25));
  CHECK(std::abs(std::abs(mid.yaw_rad) - 3.14159265358979) < 1e-6);  // the short way round
  CHECK(mid.pitch_rad == Approx(-0.02));
  CHECK(FromIsometry(TrackPoseAt(track, 0)).x_m == Approx(0.0).margin(1e-12));
  CHECK(FromIsometry(TrackPoseAt(track, 999)).z_m == Approx(0.5));
}

}  // namespace
}  // namespace adit::slam
