#include "run/scenario_yaml.h"

#include <yaml-cpp/yaml.h>

#include "io/file.h"
#include "run/yaml_reader.h"

namespace adit::run {
namespace {

using Keys = std::vector<std::string>;

std::string Stem(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  const std::size_t dot = base.find_last_of('.');
  return dot == std::string::npos || dot == 0 ? base : base.substr(0, dot);
}

std::string Folder(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? "" : path.substr(0, slash + 1);
}


void ReadDrift(YamlReader& r, const YAML::Node& n, const std::string& p, sim::DriftSpec* d) {
  if (!r.CheckKeys(n, p, {"name", "centreline", "floor_z_m", "width_m", "height_m"})) return;
  r.String(n, p, "name", &d->name);
  r.Points(n, p, "centreline", &d->centreline, 2);
  r.Doubles(n, p, "floor_z_m", &d->floor_z_m);
  r.Double(n, p, "width_m", &d->width_m, 0.5, 50.0);
  r.Double(n, p, "height_m", &d->height_m, 0.5, 20.0);
  if (!r.failed() && !d->floor_z_m.empty() && d->floor_z_m.size() != d->centreline.size()) {
    r.Fail(n["floor_z_m"], JoinPath(p, "floor_z_m") + ": " + std::to_string(d->floor_z_m.size()) +
                               " elevations for " + std::to_string(d->centreline.size()) + " centreline points");
  }
}

void ReadRoom(YamlReader& r, const YAML::Node& n, const std::string& p, sim::RoomAndPillarSpec* s) {
  if (!r.CheckKeys(n, p, {"name", "origin", "pillar_columns", "pillar_rows", "pillar_x_m", "pillar_y_m", "entry_m",
                          "floor_z_m", "height_m"})) {
    return;
  }
  r.String(n, p, "name", &s->name);
  if (n["origin"]) r.ReadPoint(n["origin"], JoinPath(p, "origin"), &s->origin);
  std::int64_t columns = s->pillar_columns, rows = s->pillar_rows;
  r.Int(n, p, "pillar_columns", &columns, 1, 100);
  r.Int(n, p, "pillar_rows", &rows, 1, 100);
  s->pillar_columns = static_cast<int>(columns);
  s->pillar_rows = static_cast<int>(rows);
  r.Double(n, p, "pillar_x_m", &s->pillar_x_m, 0.5, 200.0);
  r.Double(n, p, "pillar_y_m", &s->pillar_y_m, 0.5, 200.0);
  r.Double(n, p, "entry_m", &s->entry_m, 0.5, 50.0);
  r.Double(n, p, "floor_z_m", &s->floor_z_m);
  r.Double(n, p, "height_m", &s->height_m, 0.5, 20.0);
}

void ReadPatch(YamlReader& r, const YAML::Node& n, const std::string& p, const char* z_key, bool water,
               WorldSpec::Patch* patch) {
  Keys keys = {"polygon", z_key};
  if (water) keys.push_back("material");
  if (!r.CheckKeys(n, p, keys)) return;
  r.Points(n, p, "polygon", &patch->polygon, 3);
  r.Double(n, p, z_key, &patch->z_m);
  int material = 0;
  if (water) r.Choice(n, p, "material", {"no_return", "specular"}, &material);
  patch->material = material == 0 ? sim::Material::kNoReturn : sim::Material::kSpecular;
}

void ReadObstacles(YamlReader& r, const YAML::Node& w, const std::string& p, WorldSpec* spec) {
  ForEach(r, w, p, "beams", [&](const YAML::Node& n, const std::string& at) {
    if (!r.CheckKeys(n, at, {"a_m", "b_m", "radius_m"})) return;
    WorldSpec::Beam beam;
    r.Vector3(n, at, "a_m", beam.a_m.data());
    r.Vector3(n, at, "b_m", beam.b_m.data());
    r.Double(n, at, "radius_m", &beam.radius_m, 0.01, 2.0);
    spec->beams.push_back(beam);
  });
  ForEach(r, w, p, "rubble", [&](const YAML::Node& n, const std::string& at) {
    if (!r.CheckKeys(n, at, {"center", "floor_z_m", "length_m", "width_m", "height_m", "yaw_rad"})) return;
    WorldSpec::Rubble rubble;
    if (r.Require(n, at, "center")) r.ReadPoint(n["center"], JoinPath(at, "center"), &rubble.center);
    r.Double(n, at, "floor_z_m", &rubble.floor_z_m);
    r.Double(n, at, "length_m", &rubble.length_m, 0.1, 100.0);
    r.Double(n, at, "width_m", &rubble.width_m, 0.1, 100.0);
    r.Double(n, at, "height_m", &rubble.height_m, 0.05, 20.0);
    r.Double(n, at, "yaw_rad", &rubble.yaw_rad, -7.0, 7.0);
    spec->rubble.push_back(rubble);
  });
  ForEach(r, w, p, "rails", [&](const YAML::Node& n, const std::string& at) {
    if (!r.CheckKeys(n, at, {"polyline", "floor_z_m", "gauge_m", "height_m", "rail_width_m"})) return;
    WorldSpec::Rails rails;
    r.Points(n, at, "polyline", &rails.polyline, 2);
    r.Double(n, at, "floor_z_m", &rails.floor_z_m);
    r.Double(n, at, "gauge_m", &rails.gauge_m, 0.3, 3.0);
    r.Double(n, at, "height_m", &rails.height_m, 0.01, 1.0);
    r.Double(n, at, "rail_width_m", &rails.rail_width_m, 0.01, 0.5);
    spec->rails.push_back(rails);
  });
}

void ReadStart(YamlReader& r, const YAML::Node& n, const std::string& p, Pose2* start) {
  if (!r.CheckKeys(n, p, {"x_m", "y_m", "yaw_rad"})) return;
  r.Double(n, p, "x_m", &start->x_m);
  r.Double(n, p, "y_m", &start->y_m);
  r.Double(n, p, "yaw_rad", &start->yaw_rad, -7.0, 7.0);
}

void ReadWorld(YamlReader& r, const YAML::Node& w, const std::string& file, WorldSpec* spec) {
  const std::string p = "world";
  if (!r.CheckKeys(w, p, {"drifts", "rooms", "stoppings", "steps", "low_ceilings", "water", "beams", "rubble",
                          "rails", "start", "floor_plan", "grid"})) {
    return;
  }
  if (!w || w.IsNull()) {
    r.Fail(w, "world: missing: give world.drifts or world.floor_plan");
    return;
  }
  if (w["floor_plan"] && (w["drifts"] || w["rooms"])) {
    r.Fail(w["floor_plan"], "world.floor_plan: a floor plan cannot be combined with drifts or rooms");
    return;
  }
  if (!w["floor_plan"] && !w["drifts"] && !w["rooms"]) {
    r.Fail(w, "world: missing key 'drifts' (or 'rooms', or 'floor_plan'): the world has no free space");
    return;
  }
  if (const YAML::Node fp = w["floor_plan"]) {
    std::string image;
    if (r.Require(fp, "world.floor_plan", "file")) r.String(fp, "world.floor_plan", "file", &image);
    ReadParamsStruct(r, fp, "world.floor_plan", &spec->floor_plan, {"file"});
    spec->floor_plan_path = !image.empty() && image[0] == '/' ? image : Folder(file) + image;
    spec->start = {spec->floor_plan.start_x_m, spec->floor_plan.start_y_m, spec->floor_plan.start_yaw_rad};
  }
  ForEach(r, w, p, "drifts", [&](const YAML::Node& n, const std::string& at) {
    spec->drifts.emplace_back();
    ReadDrift(r, n, at, &spec->drifts.back());
  });
  ForEach(r, w, p, "rooms", [&](const YAML::Node& n, const std::string& at) {
    spec->rooms.emplace_back();
    ReadRoom(r, n, at, &spec->rooms.back());
  });
  ForEach(r, w, p, "stoppings", [&](const YAML::Node& n, const std::string& at) {
    if (!r.CheckKeys(n, at, {"point", "along_rad"})) return;
    WorldSpec::Stopping s;
    if (r.Require(n, at, "point")) r.ReadPoint(n["point"], JoinPath(at, "point"), &s.point);
    r.Double(n, at, "along_rad", &s.along_rad, -7.0, 7.0);
    spec->stoppings.push_back(s);
  });
  const std::pair<const char*, std::vector<WorldSpec::Patch>*> patches[] = {
      {"steps", &spec->steps}, {"low_ceilings", &spec->low_ceilings}, {"water", &spec->water}};
  for (const auto& patch : patches) {
    // Not a structured binding: clang 14 cannot capture one in the lambda below.
    const char* key = patch.first;
    std::vector<WorldSpec::Patch>* list = patch.second;
    const std::string k = key;
    const char* z_key = k == "steps" ? "floor_z_m" : k == "water" ? "surface_z_m" : "ceiling_z_m";
    ForEach(r, w, p, key, [&](const YAML::Node& n, const std::string& at) {
      list->emplace_back();
      ReadPatch(r, n, at, z_key, k == "water", &list->back());
    });
  }
  ReadObstacles(r, w, p, spec);
  if (w["start"] && !w["floor_plan"]) ReadStart(r, w["start"], "world.start", &spec->start);
  if (w["start"] && w["floor_plan"]) r.Fail(w["start"], "world.start: give the start as world.floor_plan.start_x_m, ...");
  ReadParamsStruct(r, w["grid"], "world.grid", &spec->grid);
}

void ReadMount(YamlReader& r, const YAML::Node& n, const std::string& p, MountPose* mount) {
  if (!r.CheckKeys(n, p, {"x_m", "y_m", "z_m", "roll_rad", "pitch_rad", "yaw_rad"})) return;
  r.Double(n, p, "x_m", &mount->x_m, -10.0, 10.0);
  r.Double(n, p, "y_m", &mount->y_m, -10.0, 10.0);
  r.Double(n, p, "z_m", &mount->z_m, -10.0, 10.0);
  r.Double(n, p, "roll_rad", &mount->roll_rad, -7.0, 7.0);
  r.Double(n, p, "pitch_rad", &mount->pitch_rad, -7.0, 7.0);
  r.Double(n, p, "yaw_rad", &mount->yaw_rad, -7.0, 7.0);
}

template <class Spec, class Params>
void ReadSensor(YamlReader& r, const YAML::Node& sensors, const char* key, Spec* spec, Params* params,
                const Keys& extra) {
  if (r.failed() || !sensors.IsMap() || !sensors[key]) return;
  const YAML::Node n = sensors[key];
  const std::string p = std::string("sensors.") + key;
  ReadParamsStruct(r, n, p, params, extra);
  if (r.failed() || !n.IsMap()) return;
  bool enabled = spec->enabled;
  r.Bool(n, p, "enabled", &enabled);
  spec->enabled = enabled;
  if (n["mount"]) ReadMount(r, n["mount"], JoinPath(p, "mount"), &spec->mount);
}

void ReadGasField(YamlReader& r, const YAML::Node& n, const std::string& p, sim::GasField* field) {
  if (!r.CheckKeys(n, p, {"ch4_pct", "o2_pct", "co_ppm", "pockets"})) return;
  r.Double(n, p, "ch4_pct", &field->ch4_pct, 0.0, 100.0);
  r.Double(n, p, "o2_pct", &field->o2_pct, 0.0, 100.0);
  r.Double(n, p, "co_ppm", &field->co_ppm, 0.0, 1e6);
  ForEach(r, n, p, "pockets", [&](const YAML::Node& e, const std::string& at) {
    if (!r.CheckKeys(e, at, {"center", "sigma_m", "ch4_peak_pct", "co_peak_ppm", "o2_drop_pct"})) return;
    sim::GasPocket pocket;
    if (r.Require(e, at, "center")) r.ReadPoint(e["center"], JoinPath(at, "center"), &pocket.center);
    r.Double(e, at, "sigma_m", &pocket.sigma_m, 0.1, 1e4);
    r.Double(e, at, "ch4_peak_pct", &pocket.ch4_peak_pct, 0.0, 100.0);
    r.Double(e, at, "co_peak_ppm", &pocket.co_peak_ppm, 0.0, 1e6);
    r.Double(e, at, "o2_drop_pct", &pocket.o2_drop_pct, 0.0, 100.0);
    field->pockets.push_back(pocket);
  });
}

void ReadSensors(YamlReader& r, const YAML::Node& n, Scenario* s) {
  if (!r.CheckKeys(n, "sensors", {"horizontal", "rear", "vertical", "upward", "tilt", "odometry", "gas"})) return;
  if (!n || n.IsNull()) return;
  ReadSensor(r, n, "horizontal", &s->horizontal, &s->horizontal.laser, {"enabled", "mount"});
  ReadSensor(r, n, "rear", &s->rear, &s->rear.laser, {"enabled", "mount"});
  ReadSensor(r, n, "vertical", &s->vertical, &s->vertical.laser, {"enabled", "mount"});
  ReadSensor(r, n, "upward", &s->upward, &s->upward.laser, {"enabled", "mount"});
  ReadSensor(r, n, "tilt", &s->tilt, &s->tilt.tilt, {"enabled", "mount"});
  ReadParamsStruct(r, n["odometry"], "sensors.odometry", &s->odometry);
  if (const YAML::Node gas = n["gas"]) {
    ReadParamsStruct(r, gas, "sensors.gas", &s->gas.sensor, {"enabled", "field"});
    if (!r.failed() && gas.IsMap()) {
      r.Bool(gas, "sensors.gas", "enabled", &s->gas.enabled);
      if (gas["field"]) ReadGasField(r, gas["field"], "sensors.gas.field", &s->gas.field);
    }
  }
}

}  // namespace

// The faults, the driver, the expectations and the core block: scenario_yaml_parts.cc.
void ReadFaults(YamlReader& r, const YAML::Node& n, sim::FaultPlan* plan);
void ReadDriver(YamlReader& r, const YAML::Node& n, DriverSpec* driver);
void ReadExpectations(YamlReader& r, const YAML::Node& n, std::vector<Expectation>* expectations);
void ReadCoreBlock(YamlReader& r, const YAML::Node& n, const std::string& text, Scenario* s);

namespace {

Outcome<Scenario> ParseScenarioUnguarded(const std::string& text, const std::string& file_name) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    return Error{file_name + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg};
  }
  Scenario s;
  s.source = file_name;
  s.name = Stem(file_name);
  YamlReader r(file_name);
  if (!root.IsMap()) return Error{file_name + ":1: a scenario is a mapping of keys (docs/scenarios.md)"};
  r.CheckKeys(root, "", {"description", "seed", "time_limit_s", "tick_period_s", "truth_period_s", "world", "sensors",
                         "vehicle", "faults", "driver", "core", "expectations"});
  r.String(root, "", "description", &s.description);
  std::int64_t seed = 1;
  r.Int(root, "", "seed", &seed, 0, INT64_MAX);
  s.seed = static_cast<std::uint64_t>(seed);
  r.Seconds(root, "", "time_limit_s", &s.time_limit_us, 1.0, 86400.0);
  r.Seconds(root, "", "tick_period_s", &s.tick_period_us, 0.001, 10.0);
  r.Seconds(root, "", "truth_period_s", &s.truth_period_us, 0.001, 60.0);
  if (!r.failed() && !root["world"]) r.Fail(root, "missing key 'world' (docs/scenarios.md)");
  ReadWorld(r, root["world"], file_name, &s.world);
  ReadSensors(r, root["sensors"], &s);
  ReadParamsStruct(r, root["vehicle"], "vehicle", &s.vehicle);
  ReadFaults(r, root["faults"], &s.faults);
  ReadDriver(r, root["driver"], &s.driver);
  ReadCoreBlock(r, root["core"], text, &s);
  ReadExpectations(r, root["expectations"], &s.expectations);
  if (r.failed()) return r.error();
  return s;
}

}  // namespace

Outcome<Scenario> ParseScenario(const std::string& text, const std::string& file_name) {
  // yaml-cpp reports some malformed documents by throwing from node access, not from Load.
  try {
    return ParseScenarioUnguarded(text, file_name);
  } catch (const YAML::Exception& e) {
    return Error{file_name + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg};
  }
}

Outcome<Scenario> LoadScenario(const std::string& path) {
  Outcome<std::string> text = ReadFile(path);
  if (!text.ok()) return text.error();
  Outcome<Scenario> scenario = ParseScenario(text.value(), path);
  if (!scenario.ok()) return scenario;
  Outcome<sim::World> world = BuildScenarioWorld(scenario.value());
  if (!world.ok()) return world.error();
  return scenario;
}

}  // namespace adit::run
