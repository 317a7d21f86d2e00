// The retract through the planner in the loop (docs/navigation.md item 21): dead_end seed 1
// blocks at the face 37.6 m in; the retract plans nav.retract_plans stretches backwards over
// the sweeps of the way in, then the recorded route leads. Judged on the simulator's truth:
// along the planned stretches the vehicle backs out without turning, onto the line it drove
// in on, and the whole retract still ends exited at the portal.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "io/file.h"
#include "run/runner.h"
#include "run/scenario_yaml.h"

namespace adit::run {
namespace {

struct TruthPose {
  double t_s = 0.0, x_m = 0.0, y_m = 0.0, yaw_rad = 0.0;
};

std::vector<TruthPose> ReadTruth(const std::string& path) {
  Outcome<std::string> text = ReadFile(path);
  REQUIRE(text.ok());
  std::istringstream in(text.value());
  std::vector<TruthPose> poses;
  double t = 0, x = 0, y = 0, z = 0, qx = 0, qy = 0, qz = 0, qw = 1;
  while (in >> t >> x >> y >> z >> qx >> qy >> qz >> qw) poses.push_back({t, x, y, 2.0 * std::atan2(qz, qw)});
  return poses;
}

// The frame times (s) of the trace's events called `name`.
std::vector<double> EventTimes(const std::string& trace, const std::string& name) {
  std::vector<double> times;
  std::istringstream in(trace);
  for (std::string line; std::getline(in, line);) {
    if (line.find("\"name\":\"" + name + "\"") == std::string::npos) continue;
    times.push_back(std::stod(line.substr(line.find("\"t_us\":") + 7)) * 1e-6);
  }
  return times;
}

}  // namespace

TEST_CASE("the retract backs out along planned stretches onto the way in, without turning") {
  Outcome<Scenario> s = LoadScenario(std::string(ADIT_SOURCE_DIR) + "/fixtures/scenarios/dead_end.yaml");
  REQUIRE(s.ok());
  Outcome<sim::World> world = BuildScenarioWorld(s.value());
  REQUIRE(world.ok());
  const std::string dir = "/tmp/adit_retract_plan_test";
  std::system(("rm -rf " + dir).c_str());
  RunOptions options;
  options.out_dir = dir;
  options.seed = 1;
  Outcome<RunResult> run = RunScenario(s.value(), world.value(), options);
  REQUIRE(run.ok());
  CHECK(run.value().facts.outcome == "exited");
  CHECK_FALSE(run.value().facts.collided);

  Outcome<std::string> trace = ReadFile(dir + "/trace.jsonl");
  REQUIRE(trace.ok());
  const std::vector<double> plans = EventTimes(trace.value(), "retract_plan");
  const std::vector<double> handed = EventTimes(trace.value(), "retract_route");
  REQUIRE(plans.size() == 2);  // nav.retract_plans, each a success
  REQUIRE(handed.size() == 1);
  const std::vector<TruthPose> truth = ReadTruth(dir + "/truth.tum");
  REQUIRE(!truth.empty());

  // The planned part of the retract: from the first plan to the route's taking over.
  const TruthPose* start = nullptr;
  const TruthPose* end = nullptr;
  double worst_turn_rad = 0.0, worst_off_way_in_m = 0.0;
  for (const TruthPose& p : truth) {
    if (p.t_s < plans.front()) continue;
    if (p.t_s > handed.front()) break;
    if (start == nullptr) start = &p;
    end = &p;
    worst_turn_rad = std::max(worst_turn_rad, std::abs(std::remainder(p.yaw_rad - start->yaw_rad, 2.0 * M_PI)));
    // The way in at the same distance into the drift (x: the dead end runs along +x).
    const TruthPose* in = nullptr;
    for (const TruthPose& q : truth) {
      if (q.t_s >= plans.front()) break;
      if (in == nullptr || std::abs(q.x_m - p.x_m) < std::abs(in->x_m - p.x_m)) in = &q;
    }
    REQUIRE(in != nullptr);
    worst_off_way_in_m = std::max(worst_off_way_in_m, std::abs(p.y_m - in->y_m));
  }
  REQUIRE(start != nullptr);
  INFO("backed " << start->x_m - end->x_m << " m, turned up to " << worst_turn_rad << " rad, off the way in by up to "
                 << worst_off_way_in_m << " m");
  CHECK(start->x_m - end->x_m > 8.0);  // two stretches of ~5 m, backwards (x falls)
  CHECK(worst_turn_rad < 0.15);        // never turned round (nor began to)
  CHECK(worst_off_way_in_m < 0.3);     // retraced the way in
}

}  // namespace adit::run
