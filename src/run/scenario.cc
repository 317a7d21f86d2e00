#include "run/scenario.h"

namespace adit::run {

const char* ExpectationKindName(ExpectationKind kind) {
  switch (kind) {
    case ExpectationKind::kStateReached: return "state_reached";
    case ExpectationKind::kFinalState: return "final_state";
    case ExpectationKind::kNeverCollided: return "never_collided";
    case ExpectationKind::kExitedNearStart: return "exited_near_start";
    case ExpectationKind::kRailsPctMax: return "rails_pct_max";
    case ExpectationKind::kDrivenMin: return "driven_min";
    case ExpectationKind::kStateNever: return "state_never";
  }
  return "unknown";
}

SensorTable ScenarioSensors(const Scenario& s) {
  SensorTable table;
  auto add = [&table](std::uint16_t id, SensorKind kind, const char* name, const MountPose& mount) {
    table.sensors.push_back(SensorInfo{id, kind, name, mount});
  };
  if (s.horizontal.enabled) add(kHorizontalId, SensorKind::kLaserHorizontal, "front_horizontal", s.horizontal.mount);
  if (s.rear.enabled) add(kRearHorizontalId, SensorKind::kLaserHorizontal, "rear_horizontal", s.rear.mount);
  if (s.vertical.enabled) add(kVerticalId, SensorKind::kLaserVertical, "front_vertical", s.vertical.mount);
  if (s.upward.enabled) add(kUpwardId, SensorKind::kLaserUpward, "upward", s.upward.mount);
  if (s.tilt.enabled) add(kTiltId, SensorKind::kLaserTilt, "tilting", s.tilt.mount);
  if (s.odometry.enabled) add(kOdometryId, SensorKind::kOdometry, "wheel_odometry", MountPose{});
  if (s.gas.enabled) add(kGasId, SensorKind::kGas, "gas", MountPose{});
  return table;
}

Outcome<sim::World> BuildScenarioWorld(const Scenario& s) {
  const WorldSpec& w = s.world;
  if (w.floor_plan_path) {
    Outcome<sim::World> world = sim::LoadFloorPlan(*w.floor_plan_path, w.floor_plan, w.grid);
    if (!world.ok()) return Error{s.source + ": world.floor_plan: " + world.error().message};
    return world;
  }
  sim::WorldBuilder builder(s.source);
  for (const sim::DriftSpec& drift : w.drifts) builder.AddDrift(drift);
  for (const sim::RoomAndPillarSpec& room : w.rooms) builder.AddRoomAndPillar(room);
  for (const WorldSpec::Stopping& stopping : w.stoppings) builder.AddStopping(stopping.point, stopping.along_rad);
  for (const WorldSpec::Patch& step : w.steps) builder.AddStep(step.polygon, step.z_m);
  for (const WorldSpec::Patch& low : w.low_ceilings) builder.AddLowCeiling(low.polygon, low.z_m);
  for (const WorldSpec::Patch& water : w.water) builder.AddWater(water.polygon, water.z_m, water.material);
  for (const WorldSpec::Beam& beam : w.beams) builder.AddBeam(beam.a_m, beam.b_m, beam.radius_m);
  for (const WorldSpec::Rubble& r : w.rubble) {
    builder.AddRubble(r.center, r.floor_z_m, r.length_m, r.width_m, r.height_m, r.yaw_rad);
  }
  for (const WorldSpec::Rails& r : w.rails) builder.AddRails(r.polyline, r.floor_z_m, r.gauge_m, r.height_m, r.rail_width_m);
  builder.SetStart(w.start);
  Outcome<sim::World> world = sim::World::Build(builder.Finish(), w.grid);
  if (!world.ok()) {
    // World::Build names geometry.source (the scenario file) already.
    const std::string& m = world.error().message;
    if (m.rfind(s.source, 0) == 0) return world.error();
    return Error{s.source + ": world: " + m};
  }
  return world;
}

}  // namespace adit::run
