// The second half of the scenario reader (run/scenario_yaml.h): faults, driver, core block
// and expectations.
#include <yaml-cpp/yaml.h>

#include "run/scenario.h"
#include "run/yaml_reader.h"

namespace adit::run {
namespace {

using Keys = std::vector<std::string>;

const Keys kSensorNames = {"horizontal", "vertical", "upward", "tilt", "odometry", "gas", "rear", "all"};
const std::uint16_t kSensorIds[] = {kHorizontalId, kVerticalId, kUpwardId, kTiltId, kOdometryId, kGasId,
                                    kRearHorizontalId, sim::kAllSensors};
const Keys kStateNames = {"idle", "explore", "scan", "blocked", "retract", "exited", "aborted"};


// begin_s / end_s of a window: both required, end after begin.
void ReadWindow(YamlReader& r, const YAML::Node& n, const std::string& p, sim::TimeWindow* w) {
  r.Require(n, p, "begin_s");
  r.Require(n, p, "end_s");
  r.Seconds(n, p, "begin_s", &w->begin_us);
  r.Seconds(n, p, "end_s", &w->end_us);
  if (!r.failed() && w->end_us <= w->begin_us) r.Fail(n["end_s"], JoinPath(p, "end_s") + ": must be after begin_s");
}

void ReadSensorName(YamlReader& r, const YAML::Node& n, const std::string& p, std::uint16_t* id) {
  int index = 7;  // all
  r.Choice(n, p, "sensor", kSensorNames, &index);
  *id = kSensorIds[index];
}

void ReadSensorWindows(YamlReader& r, const YAML::Node& n, const char* key, std::vector<sim::SensorWindow>* out) {
  ForEach(r, n, "faults", key, [&](const YAML::Node& e, const std::string& at) {
    if (!r.CheckKeys(e, at, {"sensor", "begin_s", "end_s"})) return;
    sim::SensorWindow w;
    ReadSensorName(r, e, at, &w.sensor_id);
    ReadWindow(r, e, at, &w.window);
    out->push_back(w);
  });
}

void ReadOperatorEvents(YamlReader& r, const YAML::Node& n, sim::FaultPlan* plan) {
  ForEach(r, n, "faults", "operator", [&](const YAML::Node& e, const std::string& at) {
    if (!r.CheckKeys(e, at, {"t_s", "action"})) return;
    sim::OperatorEvent event;
    r.Require(e, at, "t_s");
    r.Require(e, at, "action");
    r.Seconds(e, at, "t_s", &event.time_us);
    int action = 0;
    r.Choice(e, at, "action", {"start", "abort", "resume", "return"}, &action);
    event.action = static_cast<OperatorAction>(action + 1);
    if (!r.failed() && !plan->operator_events.empty() && plan->operator_events.back().time_us > event.time_us) {
      r.Fail(e["t_s"], JoinPath(at, "t_s") + ": operator events must be in time order");
    }
    plan->operator_events.push_back(event);
  });
}

}  // namespace

void ReadFaults(YamlReader& r, const YAML::Node& n, sim::FaultPlan* plan) {
  if (!r.CheckKeys(n, "faults", {"laser_dropouts", "dust", "stuck", "odometry_losses", "odometry_biases", "gas_losses",
                                 "jitter", "operator"})) {
    return;
  }
  ReadSensorWindows(r, n, "laser_dropouts", &plan->laser_dropouts);
  ReadSensorWindows(r, n, "stuck", &plan->stuck);
  ReadSensorWindows(r, n, "odometry_losses", &plan->odometry_losses);
  ReadSensorWindows(r, n, "gas_losses", &plan->gas_losses);
  ForEach(r, n, "faults", "dust", [&](const YAML::Node& e, const std::string& at) {
    if (!r.CheckKeys(e, at, {"sensor", "begin_s", "end_s", "beam_fraction"})) return;
    sim::DustWindow w;
    ReadSensorName(r, e, at, &w.sensor_id);
    ReadWindow(r, e, at, &w.window);
    r.Double(e, at, "beam_fraction", &w.beam_fraction, 0.0, 1.0);
    plan->dust.push_back(w);
  });
  ForEach(r, n, "faults", "odometry_biases", [&](const YAML::Node& e, const std::string& at) {
    if (!r.CheckKeys(e, at, {"begin_s", "end_s", "scale", "yaw_rad_per_m"})) return;
    sim::OdometryBiasWindow w;
    ReadWindow(r, e, at, &w.window);
    r.Double(e, at, "scale", &w.bias.scale, -0.5, 0.5);
    r.Double(e, at, "yaw_rad_per_m", &w.bias.yaw_rad_per_m, -0.1, 0.1);
    plan->odometry_biases.push_back(w);
  });
  ForEach(r, n, "faults", "jitter", [&](const YAML::Node& e, const std::string& at) {
    if (!r.CheckKeys(e, at, {"sensor", "begin_s", "end_s", "sigma_us", "max_us"})) return;
    sim::TimeJitter j;
    ReadSensorName(r, e, at, &j.sensor_id);
    ReadWindow(r, e, at, &j.window);
    r.Double(e, at, "sigma_us", &j.sigma_us, 0.0, 1e6);
    r.Int(e, at, "max_us", &j.max_us, 0, 1000000);
    plan->jitter.push_back(j);
  });
  ReadOperatorEvents(r, n, plan);
  std::string why;
  if (!r.failed() && !plan->IsValid(&why)) r.Fail(n, "faults: " + why);
}

void ReadDriver(YamlReader& r, const YAML::Node& n, DriverSpec* d) {
  const std::string p = "driver";
  if (!r.CheckKeys(n, p, {"kind", "route", "speed_mps", "lookahead_m", "goal_tolerance_m", "start_s"})) return;
  if (!n || n.IsNull()) return;
  int kind = 0;
  r.Choice(n, p, "kind", {"core", "route"}, &kind);
  d->kind = static_cast<DriverKind>(kind);
  if (d->kind == DriverKind::kRoute) r.Points(n, p, "route", &d->route, 2);
  if (!r.failed() && d->kind == DriverKind::kCore && n["route"]) {
    r.Fail(n["route"], "driver.route: only a driver of kind 'route' follows a route");
  }
  r.Double(n, p, "speed_mps", &d->speed_mps, 0.01, 5.0);
  r.Double(n, p, "lookahead_m", &d->lookahead_m, 0.1, 20.0);
  r.Double(n, p, "goal_tolerance_m", &d->goal_tolerance_m, 0.05, 20.0);
  r.Seconds(n, p, "start_s", &d->start_us, 0.0, 86400.0);
}

// The core block goes to ParseCoreParams as text: the file's own lines, with everything
// outside the block blanked, so its messages carry the scenario's file and line numbers.
void ReadCoreBlock(YamlReader& r, const YAML::Node& n, const std::string& text, Scenario* s) {
  if (r.failed() || !n || n.IsNull()) return;
  const int first_line = n.Mark().line, column = n.Mark().column;
  std::vector<std::string> lines;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    const std::size_t end = text.find('\n', begin);
    lines.push_back(text.substr(begin, end == std::string::npos ? std::string::npos : end - begin));
    if (end == std::string::npos) break;
    begin = end + 1;
  }
  std::string block(static_cast<std::size_t>(first_line), '\n');
  for (std::size_t i = static_cast<std::size_t>(first_line); i < lines.size(); ++i) {
    std::string line = lines[i];
    if (i == static_cast<std::size_t>(first_line)) {
      line.replace(0, std::min<std::size_t>(static_cast<std::size_t>(column), line.size()),
                   std::min<std::size_t>(static_cast<std::size_t>(column), line.size()), ' ');
    } else if (!line.empty() && line[0] != ' ' && line[0] != '#') {
      break;  // the next top-level key
    }
    block += line + "\n";
  }
  Outcome<CoreParams> params = ParseCoreParams(block, r.file());
  if (!params.ok()) {
    r.Fail(params.error());  // already "FILE:LINE: key: why" with this file's lines
    return;
  }
  s->core = params.value();
  s->core_yaml = block;
}

namespace {

void ReadExpectation(YamlReader& r, const YAML::Node& e, const std::string& at, Expectation* x) {
  r.Require(e, at, "id");
  r.Require(e, at, "kind");
  r.String(e, at, "id", &x->id);
  if (!r.failed() && x->id.empty()) r.Fail(e["id"], JoinPath(at, "id") + ": must not be empty");
  r.String(e, at, "requirement", &x->requirement);
  int kind = 0;
  r.Choice(e, at, "kind",
           {"state_reached", "final_state", "never_collided", "exited_near_start", "rails_pct_max", "driven_min",
            "state_never"},
           &kind);
  if (r.failed()) return;
  x->kind = static_cast<ExpectationKind>(kind);
  Keys keys = {"id", "requirement", "kind"};
  switch (x->kind) {
    case ExpectationKind::kStateReached: keys.insert(keys.end(), {"state", "by_s", "driven_m_max", "driven_m_min"}); break;
    case ExpectationKind::kFinalState:
    case ExpectationKind::kStateNever: keys.push_back("state"); break;
    case ExpectationKind::kNeverCollided: break;
    case ExpectationKind::kExitedNearStart: keys.push_back("radius_m"); break;
    case ExpectationKind::kRailsPctMax: keys.push_back("pct"); break;
    case ExpectationKind::kDrivenMin: keys.push_back("distance_m"); break;
  }
  if (!r.CheckKeys(e, at, keys)) return;
  int state = 0;
  if (e["state"] || x->kind == ExpectationKind::kStateReached || x->kind == ExpectationKind::kFinalState ||
      x->kind == ExpectationKind::kStateNever) {
    r.Require(e, at, "state");
    r.Choice(e, at, "state", kStateNames, &state);
  }
  x->state = static_cast<MissionState>(state);
  if (e["by_s"]) {
    TimeUs by_us = 0;
    r.Seconds(e, at, "by_s", &by_us);
    x->by_us = by_us;
  }
  if (e["driven_m_max"]) r.Double(e, at, "driven_m_max", &x->driven_m_max.emplace(), 0.0, 1e6);
  if (e["driven_m_min"]) r.Double(e, at, "driven_m_min", &x->driven_m_min.emplace(), 0.0, 1e6);
  if (x->kind == ExpectationKind::kExitedNearStart && r.Require(e, at, "radius_m")) r.Double(e, at, "radius_m", &x->value, 0.0, 1e6);
  if (x->kind == ExpectationKind::kRailsPctMax && r.Require(e, at, "pct")) r.Double(e, at, "pct", &x->value, 0.0, 100.0);
  if (x->kind == ExpectationKind::kDrivenMin && r.Require(e, at, "distance_m")) r.Double(e, at, "distance_m", &x->value, 0.0, 1e6);
}

}  // namespace

void ReadExpectations(YamlReader& r, const YAML::Node& n, std::vector<Expectation>* expectations) {
  if (r.failed() || !n || n.IsNull()) return;
  if (!n.IsSequence()) {
    r.Fail(n, "expectations: expected a list");
    return;
  }
  for (std::size_t i = 0; i < n.size() && !r.failed(); ++i) {
    const std::string at = "expectations[" + std::to_string(i) + "]";
    Expectation x;
    ReadExpectation(r, n[i], at, &x);
    for (const Expectation& other : *expectations) {
      if (!r.failed() && other.id == x.id) r.Fail(n[i]["id"], JoinPath(at, "id") + ": duplicate id '" + x.id + "'");
    }
    expectations->push_back(x);
  }
}

}  // namespace adit::run
