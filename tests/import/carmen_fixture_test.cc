// The CARMEN importer (import/carmen_reader.h) on real logs: the fixture cuts of
// mit-csail.clf and two Radish corrected logs (fixtures/logs/SOURCES.md) give the counts,
// numbers, skipped lines and time policy their lines say; a [shared] case imports every
// CARMEN log of ../shared/data when that folder exists (it passes, doing nothing, where it
// does not, e.g. in CI) and checks the counts of ../shared/data/SOURCES.md.
#include <catch2/catch.hpp>

#include <filesystem>
#include <map>
#include <string>

#include "import/carmen_reader.h"
#include "io/frame_validate.h"

namespace adit {
namespace {

constexpr double kPi = 3.14159265358979323846;

// How many frames fail the checks the frame-log writer makes (0 for a good import).
int CountInvalidFrames(const ImportedLog& log) {
  TimeOrderCheck order;
  int invalid = CheckSensorTable(log.sensors) ? 1 : 0;
  for (const Frame& frame : log.frames) {
    if (CheckFrame(frame, log.sensors) || order.Accept(frame)) ++invalid;
  }
  return invalid;
}

TEST_CASE("fixture: the first 300 lines of mit-csail.clf", "[carmen][fixture]") {
  const std::string path = std::string(ADIT_SOURCE_DIR) + "/fixtures/logs/mit-csail-head300.clf";
  Outcome<ImportedLog> read = ReadCarmenFile(path);
  INFO((read.ok() ? std::string() : read.error().message));
  REQUIRE(read.ok());
  const ImportedLog& log = read.value();
  CHECK(CountInvalidFrames(log) == 0);
  CHECK(log.stats.lines == 300);
  CHECK(log.stats.skipped == std::map<std::string, std::int64_t>{{"#", 3}});
  CHECK(log.stats.scans == 297);
  CHECK(log.stats.odometry == 297);  // no ODOM lines: from the FLASER odometry fields
  CHECK(log.stats.time_repairs == 0);
  CHECK(log.stats.time_source == TimeSource::kRecorded);
  const auto& scan = std::get<LaserScan>(log.frames[0].data);
  CHECK(scan.ranges_m.size() == 361);
  CHECK(scan.angle_increment_rad == kPi / 360);  // 0.5 degrees
  CHECK(scan.ranges_m[0] == 1.40f);
  CHECK(log.frames[0].time_us == 1134864629895182);  // ipc_timestamp, not logger_timestamp 0.086295
  const auto& odom = std::get<Odometry>(log.frames[1].data);
  CHECK(odom.x_m == 576.536523);
  CHECK(odom.y_m == 0.106594);
  CHECK(odom.yaw_rad == -2.255213);
}

TEST_CASE("fixture: gzip cuts of Radish corrected logs", "[carmen][fixture]") {
  const std::string dir = std::string(ADIT_SOURCE_DIR) + "/fixtures/logs/";
  Outcome<ImportedLog> intel = ReadCarmenFile(dir + "intel-corrected-head600.log.gz");
  REQUIRE(intel.ok());
  CHECK(CountInvalidFrames(intel.value()) == 0);
  CHECK(intel.value().stats.lines == 600);
  CHECK(intel.value().stats.scans == 24);
  CHECK(intel.value().stats.odometry == 548);
  CHECK(intel.value().stats.skipped == std::map<std::string, std::int64_t>{{"#", 2}, {"NEFF", 24}, {"PARAM", 2}});
  CHECK(intel.value().stats.time_source == TimeSource::kRecorded);
  CHECK(intel.value().stats.time_repairs == 54);
  Outcome<ImportedLog> orebro = ReadCarmenFile(dir + "orebro-corrected-head150.log.gz");
  REQUIRE(orebro.ok());
  CHECK(CountInvalidFrames(orebro.value()) == 0);
  CHECK(orebro.value().stats.time_source == TimeSource::kLineOrder);
  CHECK(orebro.value().stats.scans == 48);
  CHECK(std::get<LaserScan>(orebro.value().frames[1].data).ranges_m.size() == 181);
}

// Counts from ../shared/data/SOURCES.md (FLASER and ODOM lines per log).
struct SharedLog {
  const char* path;
  std::int64_t scans;
  std::int64_t odometry;
};

TEST_CASE("every CARMEN log of shared/data imports into valid frames", "[carmen][shared]") {
  const std::string root = std::string(ADIT_SOURCE_DIR) + "/../shared/data/carmen/";
  if (!std::filesystem::exists(root)) {
    SUCCEED("../shared/data is absent: skipped");
    return;
  }
  const SharedLog logs[] = {
      {"inesctec_slam_benchmark/mit-csail.clf", 1988, 1988},
      {"radish_corrected/intel-corrected.log.gz", 910, 14541},
      {"radish_corrected/freiburg-079-corrected.log.gz", 4791, 9725},
      {"radish_corrected/freiburg-101-corrected.log.gz", 292, 4569},
      {"radish_corrected/freiburg-campus-corrected.log.gz", 2008, 17691},
      {"radish_corrected/csail-corrected.log.gz", 406, 2394},
      {"radish_corrected/seattle-corrected.log.gz", 241, 19311},
      {"radish_corrected/infinite-corridor-corrected.log.gz", 1941, 18191},
      {"radish_corrected/orebro-corrected.log.gz", 237, 255},
      {"radish_corrected/belgioioso-corrected.log.gz", 395, 4442},
      {"radish_corrected/fhw-corrected.log.gz", 488, 13935},
      {"radish_corrected/edmonton-corrected.log.gz", 340, 6351},
      {"radish_corrected/acapulco-corrected.log.gz", 861, 12142},
  };
  for (const SharedLog& expected : logs) {
    INFO(expected.path);
    Outcome<ImportedLog> log = ReadCarmenFile(root + expected.path);
    INFO((log.ok() ? std::string() : log.error().message));
    REQUIRE(log.ok());
    CHECK(CountInvalidFrames(log.value()) == 0);
    CHECK(log.value().stats.scans == expected.scans);
    CHECK(log.value().stats.odometry == expected.odometry);
  }
}

}  // namespace
}  // namespace adit
