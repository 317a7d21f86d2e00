#include "core/core.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <variant>

#include "base/check.h"
#include "base/reason_text.h"
#include "control/gap_follower.h"
#include "control/safety_reflex.h"
#include "control/scan_points.h"
#include "io/frame_validate.h"
#include "nav/corridor_direction.h"
#include "slam/point_cloud2.h"

namespace adit {

Core::Core(const CoreParams& params, const SensorTable& sensors)
    : params_(params), sensors_(sensors), homing_(params.homing) {
  std::string why;
  ADIT_CHECK(params_.IsValid(&why));
  // The first horizontal laser facing forwards drives SLAM, the watchdog and the explore
  // behaviours; the first facing backwards (|yaw| > 90 deg) only widens the reflex's view.
  for (const SensorInfo& sensor : sensors_.sensors) {
    if (sensor.kind != SensorKind::kLaserHorizontal) continue;
    const bool faces_back = std::abs(std::remainder(sensor.T_base_sensor.yaw_rad, 2.0 * M_PI)) > 0.5 * M_PI;
    if (!faces_back && !horizontal_laser_id_) {
      horizontal_laser_id_ = sensor.id;
      T_base_horizontal_ = sensor.T_base_sensor;
    } else if (faces_back && !rear_laser_id_) {
      rear_laser_id_ = sensor.id;
      T_base_rear_ = sensor.T_base_sensor;
    }
  }
  for (const SensorInfo& sensor : sensors_.sensors) {
    if (sensor.kind == SensorKind::kLaserTilt) {
      tilt_laser_id_ = sensor.id;
      T_base_tilt_ = sensor.T_base_sensor;
      nav_available_ = params_.nav.enabled;
      break;
    }
  }
  if (nav_available_) astar_workspace_ = std::make_unique<plan::AStarWorkspace>();
  if (params_.slam_enabled) slam_ = std::make_unique<slam::Slam2d>(params_.slam);
  const bool has_odometry = std::any_of(sensors_.sensors.begin(), sensors_.sensors.end(),
                                        [](const SensorInfo& s) { return s.kind == SensorKind::kOdometry; });
  if (params_.command_odometry && !has_odometry) command_odometry_.emplace(params_.vehicle);
}

// Odometry when there is any; otherwise SLAM's estimate (a log without wheel odometry).
// Only one source ever feeds a mission, so breadcrumbs, plans and the exit use one frame.
// (SLAM first would hold the corridor better over long retracts, but in a featureless drift
// Slam2d under-reports the distance driven -- docs/vertical-slam.md -- so not yet.)
std::optional<Pose2> Core::RawPose() const {
  if (std::optional<Pose2> pose = odometry_.T_odom_base()) return pose;
  if (slam_ && slam_has_pose_) return slam_->T_map_base();
  return std::nullopt;
}

// The raw pose through homing's correction (the identity until a match near the start).
std::optional<Pose2> Core::CurrentPose() const {
  const std::optional<Pose2> raw = RawPose();
  if (!raw) return std::nullopt;
  return homing_.Correct(*raw);
}

StepOutput Core::Step(const Frame& frame) {
  StepOutput out;
  out.frame_index = frames_++;
  if (frame.time_us > now_us_) now_us_ = frame.time_us;
  out.time_us = now_us_;

  // 1. Validate: the reader checks frames from logs; this guards every other caller.
  Observation obs;
  obs.time_us = now_us_;
  if (auto why = CheckFrame(frame, sensors_)) {
    out.events.push_back(Event{"frame_rejected", *why});
  } else {
    Route(frame, &obs, &out);  // 2.
  }
  if (command_odometry_) TakeOdometry(command_odometry_->Advance(now_us_));
  obs.odometer_m = odometry_.odometer_m();
  obs.pose = CurrentPose();
  obs.route_start_reached = route_start_reached_;
  obs.retract_blocked = RetractBlocked();
  if (nav_available_ && obs.pose && supervisor_.state == MissionState::kExplore && !path_active_ && !backing_up_) {
    obs.path_wanted = path_wanted_;
  }

  // 3. The supervisor decides the mission state; after a sweep the planner may block it.
  SupervisorOutput decision = StepSupervisor(supervisor_, obs, params_.supervisor);
  out.events.insert(out.events.end(), decision.events.begin(), decision.events.end());
  AfterDecision(obs, &decision, &out);
  out.changes = decision.changes;
  out.state = supervisor_.state;

  // 4-5. The state's behaviour, then the limits and the reflex.
  Command command = Limit(Behave(out.state), &out);
  command.tilt_scan_request = decision.tilt_scan_request;
  out.command = command;
  if (command_odometry_) command_odometry_->Command(now_us_, command);

  // 6. Heartbeat.
  if (decision.heartbeat_due) {
    out.heartbeat = Telemetry{out.state, odometry_.odometer_m(), supervisor_.ch4_pct.value_or(0.0), frames_};
  }
  return out;
}

// One odometry reading, from the sensor or from the commands: the pose and odometer, and SLAM's
// motion guess.
void Core::TakeOdometry(const Odometry& odom) {
  odometry_.Add(odom);
  if (slam_) slam_->AddOdometry(now_us_, odom);
}

void Core::Route(const Frame& frame, Observation* obs, StepOutput* out) {
  if (const auto* odom = std::get_if<Odometry>(&frame.data)) {
    TakeOdometry(*odom);
  } else if (const auto* scan = std::get_if<LaserScan>(&frame.data)) {
    if (horizontal_laser_id_ && scan->sensor_id == *horizontal_laser_id_) {
      last_horizontal_scan_ = *scan;
      RefreshReflexPoints();
      RefreshFrontWalls();
      obs->horizontal_laser_frame = true;
      if (slam_) Localise(*scan, out);
      Home(false, out);
    } else if (rear_laser_id_ && scan->sensor_id == *rear_laser_id_) {
      last_rear_scan_ = *scan;
      RefreshReflexPoints();
      RefreshRearWalls();
      Home(true, out);
    }
  } else if (const auto* tilt = std::get_if<TiltScan>(&frame.data)) {
    obs->tilt_frame = true;
    obs->tilt_rad = tilt->tilt_rad;
    // Lines of a sweep: in scan (the state of the last step; the vehicle stands still).
    if (nav_available_ && tilt->scan.sensor_id == tilt_laser_id_ && supervisor_.state == MissionState::kScan) {
      if (std::optional<Pose2> pose = CurrentPose()) sweep_.Add(*tilt, T_base_tilt_, *pose);
    }
  } else if (const auto* gas = std::get_if<GasReading>(&frame.data)) {
    obs->gas = *gas;
  } else if (const auto* op = std::get_if<OperatorCommand>(&frame.data)) {
    obs->operator_action = op->action;
  }
}

// Homing (core/start_homing.h) on a scan's arrival: while still at the start, the scan joins
// the start's reference; in retract, a match when due -- on the rear laser's scans when there
// is one (it faces the way out, and the face behind the start), else on the front one's.
void Core::Home(bool rear, StepOutput* out) {
  const std::optional<Pose2> raw = RawPose();
  if (!params_.homing.enabled || !raw) return;
  const double odometer_m = odometry_.odometer_m();
  if (odometer_m < StartHoming::kStillM && homing_.WantsStart(rear)) {
    homing_.ObserveStart(rear ? ScanToPointCloud(*last_rear_scan_, T_base_rear_)
                              : ScanToPointCloud(*last_horizontal_scan_, T_base_horizontal_),
                         rear, *raw, odometer_m);
  }
  const bool trigger = rear_laser_id_.has_value() == rear;
  if (supervisor_.state != MissionState::kRetract || !trigger || !homing_.Due(*raw, odometer_m)) return;
  const PointCloud2 front = last_horizontal_scan_ ? ScanToPointCloud(*last_horizontal_scan_, T_base_horizontal_) : PointCloud2{};
  const PointCloud2 back = last_rear_scan_ ? ScanToPointCloud(*last_rear_scan_, T_base_rear_) : PointCloud2{};
  for (Event& event : homing_.Update(front, back, *raw, odometer_m)) out->events.push_back(std::move(event));
}

void Core::Localise(const LaserScan& scan, StepOutput* out) {
  const std::size_t events_before = slam_->loop_closure_events().size();
  const slam::Slam2dUpdate update = slam_->AddScan(now_us_, scan, T_base_horizontal_);
  slam_has_pose_ = true;
  out->pose = update.T_map_base;
  if (update.odometry_fallback) out->events.push_back(Event{"slam_fallback", "scan matching failed; pose from the motion guess"});
  const auto& events = slam_->loop_closure_events();
  for (std::size_t i = events_before; i < events.size(); ++i) {
    if (!events[i].accepted) continue;
    out->events.push_back(Event{"loop_closure", "local map " + std::to_string(events[i].new_map) + " to " +
                                                    std::to_string(events[i].old_map) + ", inliers " +
                                                    Fixed2(events[i].inlier_fraction)});
  }
}

void Core::AfterDecision(const Observation& obs, SupervisorOutput* decision, StepOutput* out) {
  bool sweep_ended = false;
  for (std::size_t i = 0; i < decision->changes.size(); ++i) {
    const StateChange& change = decision->changes[i];
    if (change.to == MissionState::kScan) sweep_.Clear();
    if (change.to == MissionState::kRetract) {
      if (const std::optional<Pose2> raw = RawPose()) homing_.BeginRetract(route_.route(), *raw, odometry_.odometer_m());
      retract_plan_active_ = false;
      retract_plans_made_ = 0;
      retract_planning_over_ = !nav_available_ || params_.nav.retract_plans == 0 || route_sweeps_.empty();
    }
    if (change.to != MissionState::kExplore) backing_up_ = false;
    if (change.to != MissionState::kExplore && path_active_) {
      path_active_ = false;
      path_wanted_ = std::string("left explore for ") + MissionStateName(change.to);
    }
    const TransitionId id = decision->transition_ids[i];
    if (id == TransitionId::kT13ScanComplete || id == TransitionId::kT14ScanTimeout) sweep_ended = true;
  }
  if (nav_available_ && sweep_ended && supervisor_.state == MissionState::kExplore) {
    PlanAfterSweep(obs, decision, out);
  }
  if (supervisor_.state == MissionState::kRetract && !retract_plan_active_ && !retract_planning_over_) PlanRetract(out);
}

// The figures a plan event reports, for explore's plans and the retract's alike.
namespace {
std::string PlanFigures(const nav::NavPlan& plan) {
  return std::to_string(plan.points) + " points, " + std::to_string(plan.expansions) + " expansions, goal radius " +
         Fixed2(plan.goal_radius_m) + " m";
}
}  // namespace

// A sweep this far from the previous one sees the previous one's blind band.
constexpr double kSweepMovedM = 1.0;

// Plan, reflex stop, sweep, the same plan: without a count the vehicle would do that until the
// time limit (narrow_passage). kReflexStopsMax stops on planned paths within kReflexRadiusM
// make the next plan fail, and explore blocks with the reason (3 blocked mathies seeds that
// later sweeps freed).
constexpr double kReflexRadiusM = 0.5;
constexpr int kReflexStopsMax = 8;

void Core::PlanAfterSweep(const Observation& obs, SupervisorOutput* decision, StepOutput* out) {
  const std::optional<Pose2> pose = CurrentPose();
  if (!pose) return;  // explore falls back on the widest gap
  const double corridor_yaw_rad =
      nav::EstimateCorridorYaw(route_.route().breadcrumbs, params_.nav.corridor).value_or(pose->yaw_rad);
  nav::PlanRequest request;
  request.sweep = &sweep_.points();
  // The previous sweep fills what this one cannot see (under the vehicle, the blind band
  // ahead of the bumper) only if it was taken elsewhere: after a reflex stop the vehicle
  // sweeps again where it stands, and two sweeps from one place leave the band unknown.
  const bool moved = have_previous_sweep_ && std::hypot(pose->x_m - previous_sweep_pose_.x_m,
                                                        pose->y_m - previous_sweep_pose_.y_m) >= kSweepMovedM;
  if (moved) {
    request.previous_sweep = &previous_sweep_;
  } else if (have_older_sweep_) {
    request.previous_sweep = &older_sweep_;  // have_older_sweep_ implies a previous one
  }
  request.T_odom_base = *pose;
  request.corridor_yaw_rad = corridor_yaw_rad;
  // The grid along the drift (nav/navigator.h step 5): the side walls' direction seen now
  // when both are seen, else the corridor line of the recent positions.
  request.grid_yaw_rad = corridor_yaw_rad;
  if (params_.wall_centring.enabled && last_horizontal_scan_) {
    const std::optional<WallCentring>& walls = front_walls_;
    if (walls && !walls->one_sided) request.grid_yaw_rad = pose->yaw_rad + walls->corridor_yaw_rad;
    // The squeeze (nav/navigator.h step 3): a narrow passage the laser measures, beside or ahead.
    if (walls && !walls->one_sided && walls->width_m <= params_.wall_centring.narrow_width_m_max) {
      request.narrow_width_m = walls->width_m;
    } else if (front_passage_) {
      request.narrow_width_m = front_passage_->width_m;
    }
  }
  nav::NavPlan plan;
  if (reflex_stops_here_ >= kReflexStopsMax) {
    plan.why = "reflex stops: " + std::to_string(reflex_stops_here_) + " on the planned path within " +
               Fixed2(kReflexRadiusM) + " m; the path cannot be followed here";
    reflex_stops_here_ = 0;
    reflex_anchor_.reset();
  } else {
    plan = nav::PlanAhead(request, params_.nav, params_.vehicle, astar_workspace_.get());
  }
  if (!sweep_.points().empty()) {
    if (moved) {
      older_sweep_ = std::move(previous_sweep_);
      have_older_sweep_ = true;
    }
    previous_sweep_ = sweep_.points();
    previous_sweep_pose_ = *pose;
    have_previous_sweep_ = true;
    KeepRouteSweep(*pose);
  }
  const std::string figures = PlanFigures(plan);
  if (plan.ok) {
    path_ = nav::FollowedPath{plan.path, false, 0};
    path_active_ = true;
    out->events.push_back(Event{"plan", "path " + Fixed2(plan.length_m) + " m, cost " + Fixed2(plan.cost) + ", " + figures});
    return;
  }
  path_active_ = false;
  path_wanted_ = plan.why;
  out->events.push_back(Event{"plan_failed", plan.why + " (" + figures + ")"});
  BlockOnTerrain(supervisor_, obs, plan.why, decision);
}

// Where the vehicle is across the drift, from both side walls, when a breadcrumb is due: the
// retract comes back along the same line relative to the walls (control/route_follower.h).
double Core::WallOffsetForBreadcrumb(const Pose2& pose) const {
  const double none = std::numeric_limits<double>::quiet_NaN();
  if (!params_.wall_centring.enabled || !last_horizontal_scan_ || !route_.WouldRecord(pose)) return none;
  return front_walls_ ? front_walls_->offset_m : none;
}

// Between two walls closer than narrow_width_m_max the walls seen now steer, not the plan
// (control/wall_centring.h step 5): the plan is a cell coarse and in the odometry frame of
// the last sweep. The follower's speed stays (it already slows for the turn it asked for).
// Where step 5's window sees no narrow passage (before the mouth, near the exit) the walls of
// one beside or ahead steer (step 6), but only where the path itself goes through it: a
// narrow opening straight ahead that the plan turns away from (a cross-cut, a gap between
// pillars) is not the way.
void Core::SteerByNarrowWalls(const Pose2& T_odom_base, Command* command) const {
  if (!params_.wall_centring.enabled || !last_horizontal_scan_ || command->stop || !(command->speed_mps > 0.0)) return;
  const WallCentringParams& walls = params_.wall_centring;
  const std::optional<WallCentring>& beside = front_walls_;
  if (beside && !beside->one_sided && beside->width_m <= walls.narrow_width_m_max) {
    command->curvature_inv_m = ForwardCentringCurvature(*beside, walls);
    return;
  }
  if (front_passage_ && PathEntersPassage(path_.points, T_odom_base, *front_passage_)) {
    command->curvature_inv_m = ForwardCentringCurvature(*front_passage_, walls);
    return;
  }
  // Near the exit the front laser sees the open drift, but the rear half of the vehicle is
  // still between the walls: a turn now (the smoothed path bends a few points early) swings
  // the front corner into the wall (narrow_passage seed 89). Keep to the axis behind.
  if (const auto behind = NarrowPassageBehind()) command->curvature_inv_m = ForwardCentringCurvature(*behind, walls);
}

// The rear laser's mount in the travel frame of a retract: the base frame turned by pi, so
// "ahead" is behind the vehicle.
MountPose Core::TravelFrameRear() const {
  MountPose T_travel_rear = T_base_rear_;
  T_travel_rear.x_m = -T_base_rear_.x_m;
  T_travel_rear.y_m = -T_base_rear_.y_m;
  T_travel_rear.yaw_rad = T_base_rear_.yaw_rad - M_PI;
  return T_travel_rear;
}

// Step 6 on the rear laser, measured in the travel frame and turned back: across the drift
// left and right swap, so the offset changes sign; the walls' direction, a line's, is the same.
// Only while the rear is still between the walls (they start within kBehindInsideM of the
// rear bumper): once out, the passage seen behind must not hold the vehicle on its axis where
// the path turns away.
constexpr double kBehindInsideM = 0.3;

std::optional<WallCentring> Core::NarrowPassageBehind() const {
  std::optional<WallCentring> behind = rear_passage_;
  if (!behind || behind->along_from_m > 0.5 * params_.vehicle.length_m + kBehindInsideM) return std::nullopt;
  behind->offset_m = -behind->offset_m;
  return behind;
}

// The back-up before a narrow mouth (MaybeStartBackUp): this far, at this speed.
constexpr double kBackUpM = 1.5;
constexpr double kBackUpSpeedMps = 0.2;
constexpr int kBackUpStops = 2;  // on the second reflex stop at one place
constexpr int kBackUpsMax = 2;   // back-ups from one place; then the reflex-stop count decides

constexpr double kPassageMemoryM = 10.0;  // a passage seen within this much travel counts

// A plan that arrives at a narrow passage's mouth off its axis, turned into a wall, cannot be
// followed, and from where the vehicle stands no forward arc lines it up: each sweep gives
// the same plan, the reflex stops it, and after kReflexStopsMax stops explore blocks
// (narrow_passage seed 38: 0.2 rad into the right wall with the front 0.6 m from the mouth;
// 1 of 100 seeds). There the walls are out of the laser's view (turned, too close), but they
// were measured on the approach. So on the kBackUpStops-th stop at one place, with a narrow
// passage (1.2-1.8 m, wall_centring step 6) measured within the last kPassageMemoryM of
// travel, the vehicle reverses kBackUpM, steering onto that passage's axis as the retract does
// onto a drift's (ReverseCentringCurvature: it is a line either way), then follows the same
// plan again (BackUp says why). Without such a passage no back-up starts.
void Core::MaybeStartBackUp() {
  if (!nav_available_ || reflex_stops_here_ < kBackUpStops || backups_here_ >= kBackUpsMax || !passage_line_) return;
  if (odometry_.odometer_m() - passage_line_->seen_odometer_m > kPassageMemoryM) return;
  backing_up_ = true;
  backup_from_odometer_m_ = odometry_.odometer_m();
  ++backups_here_;
}

Command Core::BackUp() {
  const double backed_m = odometry_.odometer_m() - backup_from_odometer_m_;
  if (backed_m >= kBackUpM) {
    // Drive the same plan again from its start: the plan went through the passage (the
    // planner checked floor and roof there); the vehicle had strayed from it. Now on the axis,
    // with the walls ahead in view, step 6 of wall centring steers it in. (Planning anew from
    // here found no goal: the two sweeps leave the passage's floor too patchy for the
    // footprint, squeezed or not.)
    backing_up_ = false;
    path_.segment = 0;
    path_active_ = path_.points.size() >= 2;
    path_wanted_ = path_active_ ? std::string() : "backed up " + Fixed2(backed_m) + " m from the narrow passage's mouth";
    return Command{};
  }
  Command command;
  command.stop = false;
  command.speed_mps = -kBackUpSpeedMps;
  const std::optional<Pose2> pose = CurrentPose();
  if (!pose) return command;
  // The remembered centre line in the base frame: the vehicle offset_m left of it, the line's
  // direction corridor_yaw_rad.
  const PassageLine& line = *passage_line_;
  WallCentring axis;
  axis.offset_m = -std::sin(line.yaw_odom_rad) * (pose->x_m - line.point_odom.x_m) +
                  std::cos(line.yaw_odom_rad) * (pose->y_m - line.point_odom.y_m);
  axis.corridor_yaw_rad = WrapAngle(line.yaw_odom_rad - pose->yaw_rad);
  command.curvature_inv_m = ReverseCentringCurvature(axis, params_.wall_centring);
  return command;
}

Command Core::Explore() {
  const std::optional<Pose2> pose = CurrentPose();
  if (backing_up_) return BackUp();  // (no breadcrumbs: the way back is the way in)
  if (pose) route_.Observe(*pose, params_.route, WallOffsetForBreadcrumb(*pose));
  if (nav_available_ && pose) {
    if (!path_active_) return Command{};  // stand still: the supervisor asks for a sweep (T12)
    nav::PathFollowResult follow = nav::FollowPath(&path_, *pose, params_.vehicle, params_.nav.follower);
    if (follow.done || follow.lost) {
      path_active_ = false;
      path_wanted_ = follow.reason;
    }
    SteerByNarrowWalls(*pose, &follow.command);
    return follow.command;
  }
  if (!last_horizontal_scan_) return Command{};
  return FollowWidestGap(*last_horizontal_scan_, T_base_horizontal_, params_.vehicle, params_.gap_follower).command;
}

// The offset the retract steers to: the one recorded at the breadcrumb, only where both walls
// are seen now and the vehicle fits on that line with 0.1 m to spare in the drift measured
// now; else the centre. A crumb laid beside a cross-cut measured its "centre" across the
// opening; applied to the drift's own centre (one wall and the width hint) it steers toward
// a rib.
namespace {
double RetraceOffset(const WallCentring& now, double recorded_offset_m, const VehicleParams& vehicle) {
  if (!std::isfinite(recorded_offset_m) || now.one_sided) return 0.0;
  const double room_m = 0.5 * now.width_m - 0.5 * vehicle.width_m - 0.1;
  return std::abs(recorded_offset_m) <= room_m ? recorded_offset_m : 0.0;
}
}  // namespace

// The walls the retract steers by: those behind the vehicle, where it is going, when it has
// a rear laser and they form lines; else those beside its front. The rear scan is measured in the travel frame
// (the base frame turned by pi, so "forwards" is the way the vehicle reverses) and the result
// turned back: across the drift left and right swap, so the offset changes sign; the walls'
// direction, a line's, is the same.
std::optional<WallCentring> Core::RetractWallCentring() const {
  if (last_rear_scan_) {
    std::optional<WallCentring> behind =
        MeasureWallCentring(*last_rear_scan_, TravelFrameRear(), params_.wall_centring, corridor_width_m_);
    if (behind) {
      behind->offset_m = -behind->offset_m;
      return behind;
    }
  }
  // No rear laser, or nothing line-like behind (a mouth, a face): the walls beside the front.
  return MeasureWallCentring(*last_horizontal_scan_, T_base_horizontal_, params_.wall_centring, corridor_width_m_);
}

// The sweeps the retract plans over (route_sweeps_). A sweep sees the ground from its blind
// band (~1.8 m ahead of the vehicle's centre) to ~10 m ahead, so the ground of a stretch
// ending goal_ahead_m behind a point was seen by sweeps taken up to ~goal_ahead_m + 2 m before
// it. Kept: every sweep taken within (retract_plans + 1) * goal_ahead_m of the newest, and the
// first one beyond (it sees into that reach); at most kRouteSweepsMax (~2 MB each). A sweep
// taken within kSweepMovedM of the newest replaces it (a sweep again after a reflex stop or
// a failed plan sees the same ground).
constexpr std::size_t kRouteSweepsMax = 12;

void Core::KeepRouteSweep(const Pose2& T_odom_base) {
  if (params_.nav.retract_plans == 0) return;
  auto distance_m = [&](const KeptSweep& sweep) {
    return std::hypot(T_odom_base.x_m - sweep.T_odom_base.x_m, T_odom_base.y_m - sweep.T_odom_base.y_m);
  };
  if (route_sweeps_.empty() || distance_m(route_sweeps_.front()) >= kSweepMovedM) {
    route_sweeps_.insert(route_sweeps_.begin(), KeptSweep{});
  }
  route_sweeps_.front().points = sweep_.points();
  route_sweeps_.front().T_odom_base = T_odom_base;
  const double reach_m = static_cast<double>(params_.nav.retract_plans + 1) * params_.nav.goal_ahead_m;
  while (route_sweeps_.size() > kRouteSweepsMax ||
         (route_sweeps_.size() >= 2 && distance_m(route_sweeps_[route_sweeps_.size() - 2]) >= reach_m)) {
    route_sweeps_.pop_back();
  }
}

// The retract's next goal: the breadcrumb goal_ahead_m back along the route from the vehicle
// (by the route's length, from the newest breadcrumb left). nullopt when less route than
// that is left: the start is near, the route leads.
std::optional<Point2> Core::RetractGoal(const Pose2& T_odom_base) const {
  const std::vector<Point2>& crumbs = route_.route().breadcrumbs;
  if (crumbs.empty()) return std::nullopt;
  Point2 from{T_odom_base.x_m, T_odom_base.y_m};
  double along_m = 0.0;
  for (std::size_t i = crumbs.size(); i-- > 0;) {
    along_m += std::hypot(crumbs[i].x_m - from.x_m, crumbs[i].y_m - from.y_m);
    from = crumbs[i];
    if (along_m >= params_.nav.goal_ahead_m) return crumbs[i];
  }
  return std::nullopt;
}

// The retract through the planner (nav/navigator.h step 6; docs/navigation.md item 21): from
// where explore blocked, retract_plans stretches of goal_ahead_m are planned backwards over
// the last sweeps of the way in, with the reduced stand-off, and followed; then the recorded
// route leads (breadcrumbs, the walls seen now, homing near the start). Why not the whole way:
// the kept sweeps are placed with the odometry pose of the way in, and odometry drifts on as
// the vehicle drives back (0.2 rad over 600 m in mathies), so a sweep 15 m back is still where
// the vehicle finds it and one 100 m back is not; the walls seen now are. A plan that fails
// (the sweeps do not reach, the start "in collision" with a wall the drift has moved) hands
// over to the route with an event: a false "blocked" on the way out would strand the vehicle,
// and what blocks the way out stops it anyway (the reflex, T18).
void Core::PlanRetract(StepOutput* out) {
  const std::optional<Pose2> pose = CurrentPose();
  auto hand_over = [&](const std::string& why) {
    retract_planning_over_ = true;
    out->events.push_back(Event{"retract_route", why + "; the recorded route leads from here"});
  };
  if (!pose) return;
  if (retract_plans_made_ >= params_.nav.retract_plans) return hand_over(std::to_string(retract_plans_made_) + " stretches planned");
  if (homing_.corrected()) return hand_over("homing has corrected the pose");
  const std::optional<Point2> goal = RetractGoal(*pose);
  if (!goal) return hand_over("less than " + Fixed2(params_.nav.goal_ahead_m) + " m of route left");
  const double yaw_rad = std::atan2(goal->y_m - pose->y_m, goal->x_m - pose->x_m);
  nav::PlanRequest request;
  request.sweep = &route_sweeps_.front().points;
  static const std::vector<terrain::Point3> kNone;
  request.previous_sweep = route_sweeps_.size() > 1 ? &route_sweeps_[1].points : &kNone;
  for (std::size_t i = 2; i < route_sweeps_.size(); ++i) request.older_sweeps.push_back(&route_sweeps_[i].points);
  request.T_odom_base = *pose;
  request.corridor_yaw_rad = yaw_rad;
  request.grid_yaw_rad = yaw_rad;
  request.reversing = true;
  request.goal_odom = *goal;
  if (params_.wall_centring.enabled && last_horizontal_scan_) {
    const std::optional<WallCentring> walls = RetractWallCentring();
    if (walls && !walls->one_sided) request.grid_yaw_rad = pose->yaw_rad + walls->corridor_yaw_rad;
    if (walls && !walls->one_sided && walls->width_m <= params_.wall_centring.narrow_width_m_max) {
      request.narrow_width_m = walls->width_m;
    } else if (const auto behind = NarrowPassageBehind()) {
      request.narrow_width_m = behind->width_m;
    }
  }
  nav::NavigatorParams nav = params_.nav;
  nav.length_margin_m = params_.nav.retract_length_margin_m;
  const nav::NavPlan plan = nav::PlanAhead(request, nav, params_.vehicle, astar_workspace_.get());
  const std::string figures = PlanFigures(plan);
  if (!plan.ok) return hand_over("retract plan failed: " + plan.why + " (" + figures + ")");
  ++retract_plans_made_;
  retract_plan_ = adit::Route{};
  retract_plan_.breadcrumbs.assign(plan.path.rbegin(), plan.path.rend());  // the goal is the "start"
  retract_plan_.spacing_m = params_.route.breadcrumb_spacing_m;
  retract_plan_active_ = true;
  out->events.push_back(Event{"retract_plan", "path " + Fixed2(plan.length_m) + " m back, cost " + Fixed2(plan.cost) +
                                                  ", stand-off " + Fixed2(plan.length_margin_m) + " m, " + figures});
}

// A planned stretch, reversing along it by the route follower's pure pursuit (its goal is the
// route's "start"). Only between walls narrower than narrow_width_m_max do the walls steer, as
// in explore: the plan is a cell coarse. nullopt once the stretch is done (the next step
// plans the next one) or when there is none.
std::optional<Command> Core::FollowRetractPlan(const Pose2& T_odom_base) {
  if (!retract_plan_active_) return std::nullopt;
  if (homing_.corrected()) {  // the pose jumped: the plan's frame is gone
    retract_plan_active_ = false;
    retract_planning_over_ = true;
    return std::nullopt;
  }
  RouteFollowResult follow = FollowRouteBackwards(&retract_plan_, T_odom_base, params_.vehicle, params_.route);
  if (follow.start_reached) {
    retract_plan_active_ = false;
    return std::nullopt;
  }
  if (params_.wall_centring.enabled && last_horizontal_scan_) {
    const auto walls = RetractWallCentring();
    if (walls && !walls->one_sided) corridor_width_m_ = walls->width_m;
    if (walls && !walls->one_sided && walls->width_m <= params_.wall_centring.narrow_width_m_max) {
      const double curvature_inv_m = ReverseCentringCurvature(*walls, params_.wall_centring, 0.0);
      follow.command.curvature_inv_m = curvature_inv_m;
      follow.command.speed_mps = -params_.route.retract_speed_mps /
                                 (1.0 + params_.route.turn_slowdown_m * std::abs(curvature_inv_m));
    }
  }
  return follow.command;
}

Command Core::Behave(MissionState state) {
  if (state == MissionState::kExplore) return Explore();
  const std::optional<Pose2> pose = CurrentPose();
  if (state == MissionState::kRetract) {
    if (!pose) return Command{};
    RouteFollowResult follow = FollowRouteBackwards(&route_.mutable_route(), *pose, params_.vehicle, params_.route);
    route_start_reached_ = follow.start_reached;
    // (The route's breadcrumbs are passed either way, so the route takes over where it is.)
    if (!follow.start_reached) {
      if (std::optional<Command> planned = FollowRetractPlan(*pose)) return *planned;
    }
    // Breadcrumbs say how far and which way; the side walls, when both are seen, say where
    // the middle is (odometry drift moves the breadcrumbs, not the walls).
    if (params_.wall_centring.enabled && !follow.command.stop && last_horizontal_scan_) {
      if (const auto centring = RetractWallCentring()) {
        if (!centring->one_sided) corridor_width_m_ = centring->width_m;
        const double target_m = RetraceOffset(*centring, follow.target_wall_offset_m, params_.vehicle);
        const double curvature_inv_m = ReverseCentringCurvature(*centring, params_.wall_centring, target_m);
        follow.command.curvature_inv_m = curvature_inv_m;
        follow.command.speed_mps = -params_.route.retract_speed_mps /
                                   (1.0 + params_.route.turn_slowdown_m * std::abs(curvature_inv_m));
      }
    }
    return follow.command;
  }
  return Command{};  // idle, scan, blocked, exited, aborted: stand still
}

// T18's report: the reflex has stopped the retract without a break for kRetractHeldUs. The
// retract has no plan to drop and no sweep to take: what stops it behind (a fall of rock
// across the way back) stays, so waiting longer only burns the time budget. 10 s is many
// times the reflex's own flicker (one scan period) and the ramp's reaction.
namespace {
constexpr TimeUs kRetractHeldUs = 10 * kUsPerSecond;
}  // namespace

std::string Core::RetractBlocked() const {
  if (supervisor_.state != MissionState::kRetract || !reflex_active_) return {};
  const TimeUs held_us = now_us_ - reflex_since_us_;
  if (held_us < kRetractHeldUs) return {};
  return "the reflex has held the retract for " + Seconds2(held_us) + " s: " + reflex_reason_;
}

void Core::CountReflexStop() {
  const std::optional<Pose2> pose = CurrentPose();
  if (!pose) return;
  const Point2 here{pose->x_m, pose->y_m};
  if (reflex_anchor_ && std::hypot(here.x_m - reflex_anchor_->x_m, here.y_m - reflex_anchor_->y_m) <= kReflexRadiusM) {
    ++reflex_stops_here_;
  } else {
    reflex_anchor_ = here;
    reflex_stops_here_ = 1;
    backups_here_ = 0;
  }
}

void Core::RefreshFrontWalls() {
  front_walls_.reset();
  front_passage_.reset();
  if (!params_.wall_centring.enabled || !last_horizontal_scan_) return;
  front_walls_ = MeasureWallCentring(*last_horizontal_scan_, T_base_horizontal_, params_.wall_centring);
  front_passage_ =
      MeasureNarrowPassage(*last_horizontal_scan_, T_base_horizontal_, params_.wall_centring, params_.vehicle.width_m);
  const std::optional<Pose2> pose = CurrentPose();
  if (!front_passage_ || !pose) return;
  // The centre line's point nearest the base origin: the origin is offset_m left of it.
  const double yaw_rad = front_passage_->corridor_yaw_rad;
  const Point2 on_line_base{front_passage_->offset_m * std::sin(yaw_rad), -front_passage_->offset_m * std::cos(yaw_rad)};
  passage_line_ = PassageLine{*pose * on_line_base, WrapAngle(pose->yaw_rad + yaw_rad), odometry_.odometer_m()};
}

void Core::RefreshRearWalls() {
  rear_passage_.reset();
  if (!params_.wall_centring.enabled || !last_rear_scan_) return;
  rear_passage_ = MeasureNarrowPassage(*last_rear_scan_, TravelFrameRear(), params_.wall_centring, params_.vehicle.width_m);
}

// The reflex's returns in the base frame: the front laser's, then the rear's. Made when a
// scan arrives, not in every step's Limit: frames of other sensors (odometry, ticks, tilt
// lines) come two to three times as often as scans, and remade the same points each time.
void Core::RefreshReflexPoints() {
  reflex_points_base_.clear();
  if (last_horizontal_scan_) reflex_points_base_ = ScanPointsInBase(*last_horizontal_scan_, T_base_horizontal_);
  if (last_horizontal_scan_ && last_rear_scan_) {
    const std::vector<Point2> rear = ScanPointsInBase(*last_rear_scan_, T_base_rear_);
    reflex_points_base_.insert(reflex_points_base_.end(), rear.begin(), rear.end());
  }
}

Command Core::Limit(const Command& desired, StepOutput* out) {
  Command command = ClampToVehicle(desired, params_.vehicle);
  if (last_horizontal_scan_ && !command.stop && command.speed_mps != 0.0) {
    const ReflexResult reflex = ApplySafetyReflex(command, reflex_points_base_, params_.vehicle, params_.reflex);
    if (reflex.fired && !reflex_active_) {
      out->events.push_back(Event{"reflex_stop", reflex.reason});
      reflex_since_us_ = now_us_;
    }
    reflex_reason_ = reflex.fired ? reflex.reason : std::string();
    // The path led too close to something: drop it; the next sweep sees it and replans.
    if (reflex.fired && path_active_) {
      path_active_ = false;
      path_wanted_ = "reflex stop on the path: " + reflex.reason;
      CountReflexStop();
      MaybeStartBackUp();
      if (backing_up_) {
        out->events.push_back(Event{"back_up", "reflex stop " + std::to_string(reflex_stops_here_) +
                                                   " here, a narrow passage ahead: reversing " + Fixed2(kBackUpM) +
                                                   " m onto its axis to line up"});
      }
    } else if (reflex.fired && backing_up_) {
      backing_up_ = false;  // something behind: sweep and plan from here
      path_wanted_ = "reflex stop backing up from a narrow mouth: " + reflex.reason;
    }
    reflex_active_ = reflex.fired;
    command = reflex.command;
  } else if (!(supervisor_.state == MissionState::kRetract && command.stop)) {
    reflex_active_ = false;  // (a retract's own stop -- route's end -- keeps the run of stops)
  }
  return ramp_.Apply(command, now_us_, params_.limits);
}

}  // namespace adit
