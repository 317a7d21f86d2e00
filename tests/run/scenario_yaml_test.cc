// The scenario reader's errors, message for message: an unknown key names the file, the
// line, the key path and the known keys; a value out of range names the key and the range;
// a missing world, a world that is not closed and an image that cannot be read name the
// file and why. Also: a valid file reads into the values it gives, and defaults elsewhere.
#include <catch2/catch.hpp>

#include <cstdio>
#include <string>

#include "io/file.h"
#include "run/scenario_yaml.h"
#include "sim/png_image.h"

namespace adit::run {
namespace {

const char* kWorld = R"(world:
  drifts:
    - name: main
      centreline: [[-5, 0], [40, 0]]
      width_m: 4
  start: {x_m: 0, y_m: 0, yaw_rad: 0}
)";

std::string ErrorOf(const std::string& text, const std::string& name = "s.yaml") {
  Outcome<Scenario> s = ParseScenario(text, name);
  REQUIRE_FALSE(s.ok());
  return s.error().message;
}

TEST_CASE("a valid scenario reads its values and keeps the defaults") {
  const std::string text = std::string("seed: 7\ntime_limit_s: 12.5\n") + kWorld +
                           "sensors:\n  horizontal:\n    period_us: 20000\n  gas:\n    enabled: false\n"
                           "faults:\n  laser_dropouts:\n    - {sensor: horizontal, begin_s: 2, end_s: 3.5}\n"
                           "core:\n  supervisor:\n    gas_watchdog_enabled: false\n"
                           "expectations:\n  - {id: a, requirement: REQ-3, kind: state_reached, state: retract, by_s: 9}\n";
  Outcome<Scenario> s = ParseScenario(text, "dir/name.yaml");
  REQUIRE(s.ok());
  const Scenario& v = s.value();
  CHECK(v.name == "name");
  CHECK(v.seed == 7);
  CHECK(v.time_limit_us == 12'500'000);
  CHECK(v.world.drifts.size() == 1);
  CHECK(v.world.drifts[0].centreline.size() == 2);
  CHECK(v.horizontal.laser.period_us == 20000);
  CHECK(v.horizontal.laser.beams == 181);  // default kept
  CHECK_FALSE(v.gas.enabled);
  REQUIRE(v.faults.laser_dropouts.size() == 1);
  CHECK(v.faults.laser_dropouts[0].sensor_id == kHorizontalId);
  CHECK(v.faults.laser_dropouts[0].window.end_us == 3'500'000);
  CHECK_FALSE(v.core.supervisor.gas_watchdog_enabled);
  CHECK(v.core.supervisor.ch4_retract_pct == 1.5);
  REQUIRE(v.expectations.size() == 1);
  CHECK(v.expectations[0].state == MissionState::kRetract);
  CHECK(*v.expectations[0].by_us == 9'000'000);
}

TEST_CASE("an unknown key names the file, the line, the key and the known keys") {
  CHECK(ErrorOf(std::string(kWorld) + "colour: red\n") ==
        "s.yaml:7: unknown key 'colour' (known: description, seed, time_limit_s, tick_period_s, truth_period_s, "
        "world, sensors, vehicle, faults, driver, core, expectations)");
  CHECK(ErrorOf(std::string(kWorld) + "sensors:\n  horizontal:\n    beems: 10\n") ==
        "s.yaml:9: unknown key 'sensors.horizontal.beems' (known: beams, fov_rad, period_us, range_sigma_m, "
        "range_max_m, enabled, mount)");
  CHECK(ErrorOf(std::string(kWorld) + "expectations:\n  - {id: a, kind: never_collided, radius_m: 3}\n") ==
        "s.yaml:8: unknown key 'expectations[0].radius_m' (known: id, requirement, kind)");
}

TEST_CASE("an unknown key in the core block carries the scenario's line") {
  const std::string message = ErrorOf(std::string(kWorld) + "core:\n  supervisor:\n    bogus_pct: 1\n");
  CHECK(message.rfind("s.yaml:9: unknown key 'supervisor.bogus_pct' in 'supervisor' (known: ch4_warning_pct", 0) == 0);
}

TEST_CASE("a value out of range names the key and the range") {
  std::string text = kWorld;
  text.replace(text.find("width_m: 4"), 10, "width_m: 0.1");
  CHECK(ErrorOf(text) == "s.yaml:5: world.drifts[0].width_m: 0.1 is out of range [0.5, 50]");
  CHECK(ErrorOf(std::string(kWorld) + "faults:\n  dust:\n    - {begin_s: 1, end_s: 2, beam_fraction: 1.5}\n") ==
        "s.yaml:9: faults.dust[0].beam_fraction: 1.5 is out of range [0, 1]");
  CHECK(ErrorOf(std::string(kWorld) + "faults:\n  gas_losses:\n    - {begin_s: 5, end_s: 2}\n") ==
        "s.yaml:9: faults.gas_losses[0].end_s: must be after begin_s");
  CHECK(ErrorOf(std::string(kWorld) + "sensors:\n  horizontal:\n    beams: 0\n") ==
        "s.yaml:9: sensors.horizontal: " + [] {
          sim::LaserParams p;
          p.beams = 0;
          std::string why;
          p.IsValid(&why);
          return why;
        }());
  CHECK(ErrorOf(std::string(kWorld) + "expectations:\n  - {id: a, kind: state_reached, state: lost}\n") ==
        "s.yaml:8: expectations[0].state: 'lost' is not one of idle, explore, scan, blocked, retract, exited, aborted");
}

TEST_CASE("a missing world, or one without free space, is named") {
  CHECK(ErrorOf("seed: 1\n") == "s.yaml:1: missing key 'world' (docs/scenarios.md)");
  CHECK(ErrorOf("seed: 1\nworld:\n  start: {x_m: 0, y_m: 0}\n") ==
        "s.yaml:3: world: missing key 'drifts' (or 'rooms', or 'floor_plan'): the world has no free space");
  CHECK(ErrorOf("seed: [1\n").rfind("s.yaml:", 0) == 0);
}

TEST_CASE("a floor plan that is not closed or cannot be read is named with its pixel or why") {
  const std::string dir = "/tmp/adit_run_test_plan";
  std::system(("mkdir -p " + dir).c_str());
  sim::Image image;
  image.width = 6;
  image.height = 5;
  image.channels = 1;
  image.pixels.assign(30, 0);
  for (int x = 1; x < 5; ++x) image.pixels[2 * 6 + x] = 255;
  image.pixels[2 * 6 + 0] = 255;  // free pixel on the left border: the world is open
  REQUIRE_FALSE(sim::WritePngGrey(dir + "/open.png", image, 8));
  const std::string scenario = dir + "/s.yaml";
  REQUIRE_FALSE(WriteFileAtomic(scenario, "world:\n  floor_plan:\n    file: open.png\n    start_x_m: 0.6\n    start_y_m: 0.6\n"));
  Outcome<Scenario> open = LoadScenario(scenario);
  REQUIRE_FALSE(open.ok());
  CHECK(open.error().message ==
        scenario + ": world.floor_plan: " + dir + "/open.png: pixel (0, 2): free pixel on the image border: the world is not closed");
  REQUIRE_FALSE(WriteFileAtomic(scenario, "world:\n  floor_plan:\n    file: missing.png\n"));
  Outcome<Scenario> missing = LoadScenario(scenario);
  REQUIRE_FALSE(missing.ok());
  CHECK(missing.error().message == scenario + ": world.floor_plan: " + dir + "/missing.png: cannot open");
}

}  // namespace
}  // namespace adit::run
