// Evaluation (run by hand; figures in docs/vertical-slam.md): the elevation error of vertical
// SLAM over a 300 m, 5 % grade against the simulator's truth. The world is built in code
// (tests/slam/vertical_slam_sim.h): a 4 m x 2.2 m drift, 20 m level, 300 m at 5 %, 20 m level
// at the top. The vehicle drives its centreline from 5 m into the level part to the top at
// `speed` with a lateral weave (amplitude `weave` m, wavelength 20 m, so the yaw swings by
// about +-arctan(2 pi weave / 20)); at every 75 Hz step the simulator gives the horizontal
// and vertical SICK-like scans (1 cm noise) and wheel odometry (2 cm / sqrt(m)).
//
// The horizontal estimate is either the odometry alone (--horizontal odometry) or Slam2d on
// the horizontal scans after the floor-hit filter, with odometry (--horizontal slam2d, the
// default). Printed: the height and pitch error every 25 m, the largest height error, the
// error at the top of the grade, and counts.
//   vertical_slam_eval [--horizontal slam2d|odometry|truth] [--no-wall-filter] [--no-floor-filter]
//                      [--speed 0.5] [--weave 0.3] [--seed 1] [--grade-m 300] [--grade 0.05]
//                      [--sigma 0.01] (laser range noise, m) [--key-distance 0.5] (m)
//                      [--key-yaw 0.05] (rad) [--odo-yaw-sigma 0.005] (rad/sqrt m)
//                      [--odo-distance-sigma 0.02] (m/sqrt m): the wheel odometry's noise
//                      [--key-scans 16]: scans a key is made of (VerticalSlamParams::key_scans)
//                      [--key-references 3] [--reference-distance 14] (m): the earlier keys
//                      a new key is matched against (VerticalSlamParams)
//                      [--no-key-heading]: key-to-key heading from the horizontal estimate
//                      (VerticalSlamParams::key_heading_from_scans false)
//                      [--width 4] (m): drift width  [--wall-margin 0.3] (m): VerticalFilterParams
//                      [--scans D] (m): a row per scan over the first D m (plan x, height
//                      error, pitch error, new key, wall points dropped)
//                      [--keys]: a row per key scan (plan x, height error m, pitch error mrad,
//                      the horizontal estimate's forward error m, heading error mrad)
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "sim/random.h"
#include "sim/sensors.h"
#include "slam/point_cloud2.h"
#include "slam/slam2d.h"
#include "slam/vertical_slam.h"
#include "vertical_slam_sim.h"

namespace {

using namespace adit;
using namespace adit::slam;

constexpr double kPi = 3.14159265358979323846;

struct Options {
  bool use_slam2d = true;
  bool use_truth = false;  // the true plan pose as the horizontal estimate (isolates the vertical part)
  bool wall_filter = true;
  bool floor_filter = true;
  bool key_heading = VerticalSlamParams{}.key_heading_from_scans;
  double print_scans_m = 0.0;  // > 0: a row per scan over this first distance
  bool print_keys = false;  // a row per key scan: its height, pitch and forward errors
  double speed_mps = 0.5;
  double weave_m = 0.3;
  std::uint64_t seed = 1;
  double grade_m = 300.0;
  double grade = 0.05;
  double wall_margin_m = VerticalFilterParams{}.wall_margin_m;
  double width_m = 4.0;  // drift width (a wide drift keeps the side walls out of the vertical plane)
  double sigma_m = 0.01;
  double key_distance_m = VerticalSlamParams{}.key_distance_m;
  double key_yaw_rad = VerticalSlamParams{}.key_yaw_rad;
  std::int64_t key_references = VerticalSlamParams{}.key_references;
  std::int64_t key_scans = VerticalSlamParams{}.key_scans;
  double reference_distance_m = VerticalSlamParams{}.reference_distance_m_max;
  sim::OdometryParams odometry;
};

Options Parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--horizontal") {
      const std::string v = next();
      if (v != "slam2d" && v != "odometry" && v != "truth") {
        std::fprintf(stderr, "--horizontal: '%s' is not slam2d, odometry or truth\n", v.c_str());
        std::exit(2);
      }
      o.use_slam2d = v == "slam2d";
      o.use_truth = v == "truth";
    } else if (a == "--no-wall-filter") {
      o.wall_filter = false;
    } else if (a == "--key-references") {
      o.key_references = std::atoll(next());
    } else if (a == "--no-key-heading") {
      o.key_heading = false;
    } else if (a == "--key-scans") {
      o.key_scans = std::atoll(next());
    } else if (a == "--reference-distance") {
      o.reference_distance_m = std::atof(next());
    } else if (a == "--width") {
      o.width_m = std::atof(next());
    } else if (a == "--scans") {
      o.print_scans_m = std::atof(next());
    } else if (a == "--wall-margin") {
      o.wall_margin_m = std::atof(next());
    } else if (a == "--keys") {
      o.print_keys = true;
    } else if (a == "--no-floor-filter") {
      o.floor_filter = false;
    } else if (a == "--speed") {
      o.speed_mps = std::atof(next());
    } else if (a == "--weave") {
      o.weave_m = std::atof(next());
    } else if (a == "--seed") {
      o.seed = std::strtoull(next(), nullptr, 10);
    } else if (a == "--grade-m") {
      o.grade_m = std::atof(next());
    } else if (a == "--sigma") {
      o.sigma_m = std::atof(next());
    } else if (a == "--key-distance") {
      o.key_distance_m = std::atof(next());
    } else if (a == "--odo-yaw-sigma") {
      o.odometry.yaw_sigma_rad_per_sqrt_m = std::atof(next());
    } else if (a == "--odo-distance-sigma") {
      o.odometry.distance_sigma_m_per_sqrt_m = std::atof(next());
    } else if (a == "--key-yaw") {
      o.key_yaw_rad = std::atof(next());
    } else if (a == "--grade") {
      o.grade = std::atof(next());
    } else {
      std::fprintf(stderr, "unknown option %s (see the file's header)\n", a.c_str());
      std::exit(2);
    }
  }
  if (!(o.speed_mps > 0.0 && o.speed_mps <= 5.0) || !(o.grade_m > 0.0) || !(o.weave_m >= 0.0)) {
    std::fprintf(stderr, "--speed in (0, 5], --grade-m > 0, --weave >= 0\n");
    std::exit(2);
  }
  return o;
}

// The driven plan pose at distance s along the centreline from the start.
Pose2 PlanPose(double x0_m, double s_m, double weave_m) {
  const double k = 2.0 * kPi / 20.0;
  return Pose2{x0_m + s_m, weave_m * std::sin(k * s_m), std::atan(weave_m * k * std::cos(k * s_m))};
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = Parse(argc, argv);
  vs_testing::RampSpec spec;
  spec.grade_m = o.grade_m;
  spec.grade = o.grade;
  spec.width_m = o.width_m;
  const sim::World world = vs_testing::RampWorld(spec);
  sim::LaserParams laser;
  laser.range_sigma_m = o.sigma_m;
  sim::Rng rng(o.seed);
  sim::OdometryModel odometry(o.odometry, 4);

  VerticalSlamParams params;
  params.filters.wall_filter = o.wall_filter;
  params.filters.floor_filter = o.floor_filter;
  params.key_distance_m = o.key_distance_m;
  params.key_yaw_rad = o.key_yaw_rad;
  params.key_references = o.key_references;
  params.key_scans = o.key_scans;
  params.key_heading_from_scans = o.key_heading;
  params.filters.wall_margin_m = o.wall_margin_m;
  params.reference_distance_m_max = o.reference_distance_m;
  std::string why;
  if (!params.IsValid(&why)) {
    std::fprintf(stderr, "%s\n", why.c_str());
    return 2;
  }
  const Pose2 start = world.start();
  const double x0_m = start.x_m;
  const Pose3 T_world_start = vs_testing::TruthPose3(
      sim::VehiclePose3(world, PlanPose(x0_m, 0.0, o.weave_m), vs_testing::kVehicleLength_m,
                        vs_testing::kVehicleWidth_m));
  VerticalSlam vertical(params, T_world_start);
  Slam2d horizontal{Slam2dParams{}};
  const MountPose h_mount = sim::DefaultMount(SensorKind::kLaserHorizontal);
  const MountPose v_mount = sim::DefaultMount(SensorKind::kLaserVertical);

  const double end_m = spec.grade_m + 0.5 * spec.flat_after_m - x0_m;  // to the middle of the top
  const double step_m = o.speed_mps * static_cast<double>(laser.period_us) * 1e-6;
  const double z0_m = T_world_start.z_m;
  double worst_z_m = 0.0, worst_at_m = 0.0, worst_pitch_rad = 0.0, top_error_m = 0.0;
  std::int64_t floor_dropped = 0, floor_scans = 0;
  double next_print_m = 0.0;
  double first_h_x_m = 0.0;  // the horizontal estimate's x at the first step (odometry starts at 0)
  Pose2 previous = PlanPose(x0_m, 0.0, o.weave_m);
  std::printf("  plan_x_m  truth_z_m  error_z_m  error_pitch_mrad\n");
  for (std::int64_t k = 0;; ++k) {
    const double s_m = static_cast<double>(k) * step_m;
    if (s_m > end_m) break;
    const TimeUs t_us = k * laser.period_us;
    const Pose2 plan = PlanPose(x0_m, s_m, o.weave_m);
    const vs_testing::Reading r = vs_testing::Sense(world, plan, laser, rng);
    const Odometry odo = odometry.Update(previous, plan, sim::OdometryBias{}, rng);
    previous = plan;

    const HorizontalFilterResult filtered = vertical.FilterHorizontal(r.horizontal, h_mount);
    floor_dropped += filtered.dropped;
    floor_scans += filtered.dropped > 0 ? 1 : 0;
    Pose2 T_map_base{odo.x_m, odo.y_m, odo.yaw_rad};
    if (o.use_truth) T_map_base = plan;
    if (o.use_slam2d) {
      horizontal.AddOdometry(t_us, odo);
      T_map_base = horizontal.AddScan(t_us, filtered.scan, h_mount).T_map_base;
    }
    if (k == 0) first_h_x_m = T_map_base.x_m;
    vertical.AddHorizontal(t_us, T_map_base, ScanToPointCloud(filtered.scan, h_mount));
    const VerticalSlamUpdate update = vertical.AddVerticalScan(t_us, r.vertical, v_mount);

    const Pose3 truth = vs_testing::TruthPose3(r.T_world_base);
    const double error_z_m = (update.T_world_base.z_m - z0_m) - (truth.z_m - z0_m);
    const double error_pitch_rad = update.T_world_base.pitch_rad - truth.pitch_rad;
    if (std::abs(error_z_m) > std::abs(worst_z_m)) worst_z_m = error_z_m, worst_at_m = plan.x_m;
    worst_pitch_rad = std::max(worst_pitch_rad, std::abs(error_pitch_rad));
    if (plan.x_m <= spec.grade_m) top_error_m = error_z_m;
    if (o.print_scans_m > 0.0 && s_m < o.print_scans_m) {
      std::printf("scan %10.4f %+10.4f %+10.4f %d %d %d %.2f %d\n", plan.x_m, error_z_m, 1e3 * error_pitch_rad, update.new_key ? 1 : 0,
                  update.wall_points_dropped, update.wall.grazed ? 1 : 0, update.wall.found ? update.wall.forward_m : -1.0, update.points);
    }
    if (o.print_keys && update.new_key) {
      // Forward error: the horizontal estimate's plan distance since the start minus the true one.
      std::printf("key %10.2f %+10.4f %+10.4f %+10.4f %+10.4f\n", plan.x_m, error_z_m, 1e3 * error_pitch_rad,
                  (T_map_base.x_m - first_h_x_m) - (plan.x_m - x0_m),
                  1e3 * std::remainder(update.T_world_base.yaw_rad - truth.yaw_rad, 2.0 * kPi));
    }
    if (s_m >= next_print_m) {
      std::printf("%10.1f %10.3f %+10.3f %+12.3f\n", plan.x_m, truth.z_m, error_z_m, 1e3 * error_pitch_rad);
      next_print_m += 25.0;
    }
  }
  const VerticalSlamStats& st = vertical.stats();
  std::printf("grade %.0f m at %.1f %%: height error at the top of the grade %+.3f m; largest %+.3f m at x %.1f m;"
              " largest pitch error %.3f mrad\n",
              spec.grade_m, 100.0 * spec.grade, top_error_m, worst_z_m, worst_at_m, 1e3 * worst_pitch_rad);
  std::printf("vertical scans %lld: matched %lld, failed %lld, degenerate %lld, keys %lld (heading matched %lld), wall-filtered %lld;"
              " horizontal scans with floor/roof hits dropped %lld (%lld beams); horizontal %s\n",
              static_cast<long long>(st.scans), static_cast<long long>(st.matched),
              static_cast<long long>(st.failures), static_cast<long long>(st.degenerate),
              static_cast<long long>(st.keys), static_cast<long long>(st.heading_matched_keys),
              static_cast<long long>(st.wall_filtered_scans),
              static_cast<long long>(floor_scans), static_cast<long long>(floor_dropped),
              o.use_slam2d ? "slam2d" : o.use_truth ? "truth" : "odometry");
  return std::abs(worst_z_m) <= 0.1 ? 0 : 1;
}
