// The pure, time-stepped core: Core::Step(frame) -> StepOutput. All state is inside; no
// clock, thread, file or randomness, so the same frames give the same outputs on every run,
// build type and compiler (docs/determinism.md).
//
// One step (Core::Step), in this order:
//   1. validate the frame (io/frame_validate.h); a bad frame is dropped with an event;
//   2. route it by sensor: odometry -> pose and odometer (with command_odometry and no
//      odometry sensor, the motion of the core's own commands instead, every step);
//      horizontal laser -> latest scan;
//      tilt laser, gas, operator -> the supervisor's observation;
//   3. the mission supervisor decides the state (mission/supervisor.h);
//   4. the state's behaviour proposes a command: explore -> the planned path (PD follower),
//      a back-up onto a narrow passage's axis after reflex stops at its mouth
//      (docs/navigation.md item 20), or, without the planner, the widest gap (the route is
//      recorded either way, but not while backing up);
//      retract -> reverse: first along stretches planned backwards over the last sweeps
//      of the way in (PlanRetract, nav/navigator.h step 6), then along the route;
//      anything else -> stop;
//   5. command limits: clamp to the vehicle, then the safety reflex, then the speed ramp;
//   6. heartbeat telemetry when due.
// The planner (nav/navigator.h) runs when the sensor table has a tilt laser, nav.enabled is
// set and a pose exists: tilt lines that arrive in scan build the sweep's cloud (step 2);
// when a sweep ends (T13, T14) the core plans at once, after step 3 -- a path to follow in
// explore, or, if no path exists, explore -> blocked (T16) with the planner's reason; T17
// then drives out. Near the start the retract's scans are matched to the start's first ones
// (core/start_homing.h); an accepted match corrects the pose from then on. In explore without a path (none yet, done, lost) the core stops and
// asks for a sweep (Observation::path_wanted -> T12).
// With slam_enabled, step 2 also feeds odometry and horizontal scans to Slam2d; its pose
// estimate (T_map_base) and loop closures go into the output. Graph optimisation happens
// inside that call, at a fixed point of the step, never in the background.
// Time is the frame time; frames of different sensors may arrive slightly out of order, so
// the core's clock is the largest frame time seen (never decreasing).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "base/frame.h"
#include "base/step_output.h"
#include "control/command_limits.h"
#include "control/route_follower.h"
#include "control/wall_centring.h"
#include "core/command_odometry.h"
#include "core/core_params.h"
#include "core/odometry_tracker.h"
#include "core/start_homing.h"
#include "mission/supervisor.h"
#include "nav/navigator.h"
#include "nav/path_follower.h"
#include "nav/sweep_cloud.h"
#include "plan/astar.h"
#include "slam/slam2d.h"

namespace adit {

class Core {
 public:
  // `params` must be valid (CoreParams::IsValid); `sensors` is the frame log's table.
  Core(const CoreParams& params, const SensorTable& sensors);

  StepOutput Step(const Frame& frame);

  MissionState state() const { return supervisor_.state; }

 private:
  void Route(const Frame& frame, Observation* obs, StepOutput* out);
  void Localise(const LaserScan& scan, StepOutput* out);
  void RefreshReflexPoints();
  void RefreshFrontWalls();
  void RefreshRearWalls();
  void TakeOdometry(const Odometry& odom);
  void Home(bool rear, StepOutput* out);
  std::optional<Pose2> RawPose() const;
  std::optional<Pose2> CurrentPose() const;
  void AfterDecision(const Observation& obs, SupervisorOutput* decision, StepOutput* out);
  void PlanAfterSweep(const Observation& obs, SupervisorOutput* decision, StepOutput* out);
  Command Behave(MissionState state);
  Command Explore();
  Command BackUp();
  void MaybeStartBackUp();
  double WallOffsetForBreadcrumb(const Pose2& pose) const;
  void SteerByNarrowWalls(const Pose2& T_odom_base, Command* command) const;
  std::optional<WallCentring> RetractWallCentring() const;
  void KeepRouteSweep(const Pose2& T_odom_base);
  void PlanRetract(StepOutput* out);
  std::optional<Point2> RetractGoal(const Pose2& T_odom_base) const;
  std::optional<Command> FollowRetractPlan(const Pose2& T_odom_base);
  std::optional<WallCentring> NarrowPassageBehind() const;
  MountPose TravelFrameRear() const;
  void CountReflexStop();
  std::string RetractBlocked() const;
  Command Limit(const Command& desired, StepOutput* out);

  CoreParams params_;
  SensorTable sensors_;
  std::optional<std::uint16_t> horizontal_laser_id_;  // the first horizontal laser in the table
  MountPose T_base_horizontal_;
  std::optional<std::uint16_t> rear_laser_id_;  // the first horizontal laser facing backwards
  MountPose T_base_rear_;

  SupervisorState supervisor_;
  OdometryTracker odometry_;
  std::optional<CommandOdometry> command_odometry_;  // params.command_odometry and no odometry sensor
  RouteRecorder route_;
  StartHoming homing_;  // the retract's end measured against the start's scans
  SpeedRamp ramp_;
  std::unique_ptr<slam::Slam2d> slam_;  // only with params.slam_enabled
  bool slam_has_pose_ = false;          // a scan has reached slam_

  // The planner (nav_available_: a tilt laser and nav.enabled).
  bool nav_available_ = false;
  std::uint16_t tilt_laser_id_ = 0;
  MountPose T_base_tilt_;
  nav::SweepCloud sweep_;                       // the sweep being taken (scan)
  std::vector<terrain::Point3> previous_sweep_; // the last finished sweep's points
  bool have_previous_sweep_ = false;
  Pose2 previous_sweep_pose_;                    // where it was taken
  std::optional<Point2> reflex_anchor_;          // where the latest run of reflex stops began
  int reflex_stops_here_ = 0;                    // reflex stops on a path within kReflexRadiusM of it
  int backups_here_ = 0;                         // back-ups from that place (MaybeStartBackUp)
  bool backing_up_ = false;                      // explore: reversing from a narrow mouth
  double backup_from_odometer_m_ = 0.0;          // the odometer when it began
  // The latest narrow passage measured ahead (front_passage_), its centre line in the pose
  // frame: the back-up steers onto it after the walls have gone out of view.
  struct PassageLine {
    Point2 point_odom;
    double yaw_odom_rad = 0.0;
    double seen_odometer_m = 0.0;
  };
  std::optional<PassageLine> passage_line_;
  std::vector<terrain::Point3> older_sweep_;     // the one before, taken elsewhere
  bool have_older_sweep_ = false;
  // The retract's plans (PlanRetract): the last sweeps of the way in, newest first, each taken
  // at least kSweepMovedM from the next (a sweep again where one was taken replaces it).
  struct KeptSweep {
    std::vector<terrain::Point3> points;  // odometry frame
    Pose2 T_odom_base;                    // where it was taken
  };
  std::vector<KeptSweep> route_sweeps_;
  adit::Route retract_plan_;                // the planned stretch as breadcrumbs: its goal first
  bool retract_plan_active_ = false;   // the retract follows retract_plan_
  bool retract_planning_over_ = true;  // the recorded route alone leads from here
  std::int64_t retract_plans_made_ = 0;
  nav::FollowedPath path_;
  bool path_active_ = false;                    // explore has a path to follow
  std::string path_wanted_ = "no plan yet";     // why not, when !path_active_
  std::unique_ptr<plan::AStarWorkspace> astar_workspace_;
  std::optional<LaserScan> last_horizontal_scan_;
  std::optional<LaserScan> last_rear_scan_;    // the rear laser's: the reflex's view behind
  std::vector<Point2> reflex_points_base_;     // both scans' returns, base frame (RefreshReflexPoints)
  // The walls of the latest scans (RefreshFrontWalls / RefreshRearWalls), measured when a scan
  // arrives, not at every step that reads them; nullopt also when wall centring is off.
  std::optional<WallCentring> front_walls_;    // MeasureWallCentring, no width hint
  std::optional<WallCentring> front_passage_;  // MeasureNarrowPassage
  std::optional<WallCentring> rear_passage_;   // MeasureNarrowPassage in the travel frame, not yet turned back
  bool route_start_reached_ = false;           // retract: the route follower passed the start
  std::optional<double> corridor_width_m_;  // the retract's last two-sided wall measurement
  bool reflex_active_ = false;  // to report reflex stops once, not on every step
  TimeUs reflex_since_us_ = 0;  // when the current run of reflex stops began
  std::string reflex_reason_;   // the latest reflex stop's reason while it holds
  TimeUs now_us_ = 0;
  std::int64_t frames_ = 0;
};

}  // namespace adit
