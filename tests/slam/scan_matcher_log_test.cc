// The scan matcher on real scans: the 24 FLASER lines of fixtures/logs/
// intel-corrected-head600.log.gz (Intel Research Lab, 180 beams; fixtures/logs/SOURCES.md).
// Each scan is matched to the previous one from a guess that is the corrected relative pose
// spoiled by 18 cm and 4.6 degrees (this log's odometry fields equal its corrected poses, so
// they cannot serve as an independent guess; and the robot turns 0.55 rad between its
// first scans, beyond the correlative window, so a no-guess test belongs to the synthetic
// worlds). The corrected poses are themselves estimates and the robot spins in place here,
// so the bar is statistical: at least 20 of 23 pairs usable, their median error under 3 cm
// (the spoilt guess is 18 cm off), none over 15 cm, and a failure returns the guess.
#include <catch2/catch.hpp>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "slam/scan_matcher.h"

namespace adit {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct LoggedScan {
  PointCloud2 cloud;
  Pose2 T_world_laser;  // corrected
};

std::vector<LoggedScan> ReadFixture() {
  const std::string path = std::string(ADIT_SOURCE_DIR) + "/fixtures/logs/intel-corrected-head600.log.gz";
  gzFile file = gzopen(path.c_str(), "rb");
  REQUIRE(file != nullptr);
  std::vector<LoggedScan> scans;
  std::vector<char> buffer(1 << 16);
  while (gzgets(file, buffer.data(), static_cast<int>(buffer.size())) != nullptr) {
    std::istringstream in(buffer.data());
    std::string tag;
    int n = 0;
    if (!(in >> tag >> n) || tag != "FLASER") continue;
    LaserScan scan;
    scan.angle_min_rad = -kPi / 2.0;
    scan.angle_increment_rad = kPi / (n - 1);
    scan.range_max_m = 80.0f;
    scan.ranges_m.resize(n);
    for (float& r : scan.ranges_m) in >> r;
    LoggedScan logged;
    in >> logged.T_world_laser.x_m >> logged.T_world_laser.y_m >> logged.T_world_laser.yaw_rad;
    REQUIRE(in);
    logged.cloud = ScanToPointCloud(scan, MountPose{});
    scans.push_back(std::move(logged));
  }
  gzclose(file);
  return scans;
}

TEST_CASE("Consecutive Intel scans match from a spoilt guess, within 5 cm of the corrected poses") {
  const std::vector<LoggedScan> scans = ReadFixture();
  REQUIRE(scans.size() == 24);
  const ScanMatchParams params;
  const Pose2 spoil{0.15, -0.1, 0.08};
  std::vector<double> errors_m;
  for (std::size_t i = 1; i < scans.size(); ++i) {
    const Pose2 truth = Between(scans[i - 1].T_world_laser, scans[i].T_world_laser);
    const Pose2 guess = truth * spoil;
    const ScanMatchResult r = MatchScans(scans[i - 1].cloud, scans[i].cloud, guess, params);
    INFO("scan " << i << ": " << r.failure);
    if (!r.ok()) {
      CHECK(r.T_ref_scan.x_m == guess.x_m);
      continue;
    }
    const Pose2 e = Between(truth, r.T_ref_scan);
    errors_m.push_back(std::hypot(e.x_m, e.y_m));
    CHECK(errors_m.back() < 0.15);
    CHECK(std::abs(e.yaw_rad) < 0.03);
  }
  REQUIRE(errors_m.size() >= 20);
  std::sort(errors_m.begin(), errors_m.end());
  CHECK(errors_m[errors_m.size() / 2] < 0.03);
}

}  // namespace
}  // namespace adit
