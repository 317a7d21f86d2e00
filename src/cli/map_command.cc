// `adit map LOG --out DIR [--no-odometry] [--odometry-only] [--no-loop-closure] [--params FILE]
//  [--no-refine-scans] [--refine-param NAME=VALUE]... [--laser-mount X,Y,YAW]`: offline 2-D SLAM (slam/slam2d.h) over a frame
// log, a ROS 1 bag (.bag) or a CARMEN log. Slam2d's trajectory is then refined by a scan-level pose
// graph (slam/scan_refinement.h; on unless --no-refine-scans or the params file's
// scan_refinement.enabled: false), and the trajectory, grid and 3-D products use the refined poses
// (graph.g2o stays the local-map graph). FILE is the core's params tree plus a scan_refinement
// group (cli/params_file.h; `adit params print --map` shows it). Writes
//   DIR/trajectory.tum   one pose per scan at the scan's own stamp (TUM, for evo and
//                        `adit eval relations`)
//   DIR/graph.g2o        the optimised graph of local maps
//   DIR/map.pgm, map.yaml, map.png   the occupancy grid (ROS map_server form) and a picture
//   DIR/summary.json     counts (scans, fallbacks, relocalizations, local maps, loop closures)
//   DIR/loop_closures.jsonl  every loop-closure candidate matched: accepted, or why not
//   DIR/scan_edges.jsonl     with the refinement: every cross-pass edge (scan stamps, correction, inliers);
//                            summary.json "scan_refinement" has its counts
// and, when the log has upward, vertical or tilt lasers (mapping/volumetric_map.h):
//   DIR/cloud.ply, mesh.ply   the 3-D point cloud and the cross-section mesh (PLY)
//   DIR/sections.csv          a cross-section profile every 5 m (width, height, area)
//   DIR/elevation.csv         the route's elevation every metre
//   summary.json "volumetric" counts, the void volume (m^3) and the voxel counts
// placed with vertical SLAM's pose (x, y, z, yaw, pitch; slam/vertical_slam_track.h) when the
// log has a vertical laser, else with the 2-D pose at z = 0, level; "pose_source" says which.
// and prints its wall time to stdout; progress goes to stderr. Frames are fed in log order,
// exactly as Core::Step will feed them. --odometry-only writes the raw odometry nearest each
// scan's stamp instead of SLAM (the evaluator's reference check).
#include <filesystem>
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#ifdef ADIT_HAVE_RENDER
#include "render/report.h"
#endif
#include "cli/commands.h"
#include "cli/params_file.h"
#include "import/carmen_reader.h"
#include "io/file.h"
#include "io/frame_log_format.h"
#include "io/frame_log_reader.h"
#include "io/json_writer.h"
#include "io/map_writers.h"
#include "slam/occupancy_grid.h"
#include "base/params.h"
#include "slam/pose_graph_io.h"
#include "slam/scan_refinement.h"
#include "slam/slam2d.h"
#ifdef ADIT_HAVE_ROSBAG
#include "rosbag/bag_reader.h"
#endif
#ifdef ADIT_HAVE_MAPPING
#include <Eigen/Geometry>
#include <cmath>

#include "mapping/products.h"
#include "mapping/volumetric_map.h"
#endif
#ifdef ADIT_HAVE_VERTICAL_SLAM
#include "slam/vertical_slam_track.h"
#endif

namespace adit::cli {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

struct LoadedLog {
  SensorTable sensors;
  std::vector<Frame> frames;
};

bool EndsWith(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() && text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// A frame log by its magic bytes, a bag by its name, anything else as CARMEN text.
Outcome<LoadedLog> LoadLog(const std::string& path) {
  if (EndsWith(path, ".bag")) {
#ifdef ADIT_HAVE_ROSBAG
    Outcome<ImportedLog> log = ReadRosBag(path, BagImportOptions{});
    if (!log.ok()) return log.error();
    return LoadedLog{std::move(log.value().sensors), std::move(log.value().frames)};
#else
    return Error{path + ": this build has no ROS bag reader (configured with -DADIT_ROSBAG=OFF)"};
#endif
  }
  Outcome<std::string> bytes = ReadFile(path);
  if (!bytes.ok()) return bytes.error();
  if (bytes.value().size() >= sizeof kFrameLogMagic &&
      std::memcmp(bytes.value().data(), kFrameLogMagic, sizeof kFrameLogMagic) == 0) {
    Outcome<FrameLogContents> log = ReadFrameLog(std::move(bytes.value()), path);
    if (!log.ok()) return log.error();
    if (log.value().error) return *log.value().error;
    return LoadedLog{std::move(log.value().sensors), std::move(log.value().frames)};
  }
  Outcome<ImportedLog> log = ReadCarmenFile(path);
  if (!log.ok()) return log.error();
  return LoadedLog{std::move(log.value().sensors), std::move(log.value().frames)};
}

// The first sensor of `kind` in the table, or -1.
int FirstSensor(const SensorTable& sensors, SensorKind kind) {
  for (const SensorInfo& info : sensors.sensors) {
    if (info.kind == kind) return info.id;
  }
  return -1;
}

// Raw odometry at each scan's stamp: the reading nearest in time (ties: the earlier). This
// reproduces the reference figures for the Intel bag to every printed digit
// (7.38 +- 14.35 m, 39.3 +- 53.7 deg; 0.030 m / 1.63 deg under 3 s), which linear
// interpolation between readings (0.033 m / 1.70 deg) and the latest reading (0.029 m /
// 1.65 deg) do not.
std::vector<StampedPose> OdometryAtScans(const LoadedLog& log, int laser_id, int odom_id) {
  std::vector<StampedPose> odometry;
  std::vector<TimeUs> scan_times;
  for (const Frame& frame : log.frames) {
    if (const auto* o = std::get_if<Odometry>(&frame.data); o && o->sensor_id == odom_id) {
      odometry.push_back({frame.time_us, Pose2{o->x_m, o->y_m, o->yaw_rad}});
    } else if (const auto* s = std::get_if<LaserScan>(&frame.data); s && s->sensor_id == laser_id) {
      scan_times.push_back(frame.time_us);
    }
  }
  std::vector<StampedPose> out;
  std::size_t j = 0;
  for (TimeUs t : scan_times) {
    while (j + 1 < odometry.size() && odometry[j + 1].time_us <= t) ++j;
    std::size_t nearest = j;
    if (j + 1 < odometry.size() && odometry[j + 1].time_us - t < t - odometry[j].time_us) nearest = j + 1;
    out.push_back({t, odometry.empty() ? Pose2{} : odometry[nearest].T_map_base});
  }
  return out;
}

struct MapRun {
  std::vector<StampedPose> trajectory;
  slam::PoseGraph graph;
  std::string summary;
  std::string loop_closures;  // one JSON line per candidate matched
  std::string refinement_edges;  // --refine-scans: one JSON line per cross-pass edge
};

// Feeds every frame to Slam2d in log order, with progress every 10 % on stderr.
MapRun RunSlam(const LoadedLog& log, int laser_id, int odom_id, const slam::Slam2dParams& params, bool quiet) {
  slam::Slam2d slam(params);
  const SensorInfo* laser = log.sensors.Find(static_cast<std::uint16_t>(laser_id));
  const Clock::time_point start = Clock::now();
  std::size_t next_report = log.frames.size() / 10;
  for (std::size_t i = 0; i < log.frames.size(); ++i) {
    const Frame& frame = log.frames[i];
    if (const auto* o = std::get_if<Odometry>(&frame.data); o && o->sensor_id == odom_id) {
      slam.AddOdometry(frame.time_us, *o);
    } else if (const auto* s = std::get_if<LaserScan>(&frame.data); s && s->sensor_id == laser_id) {
      slam.AddScan(frame.time_us, *s, laser->T_base_sensor);
    }
    if (!quiet && i + 1 >= next_report && next_report > 0) {
      const slam::Slam2dStats& st = slam.stats();
      std::fprintf(stderr, "adit map: %3zu %% of frames, %lld scans, %lld local maps, %lld loop closures, %.1f s\n",
                   (i + 1) * 100 / log.frames.size(), static_cast<long long>(st.scans),
                   static_cast<long long>(st.local_maps), static_cast<long long>(st.loop_closures), SecondsSince(start));
      next_report += log.frames.size() / 10;
    }
  }
  // The end of the log: the last local map is finished and its loop candidates tried (a
  // route that ends where it began closes only here), before any output is written.
  slam.Finish();
  const slam::Slam2dStats& st = slam.stats();
  MapRun run{slam.Trajectory(), slam.graph(), "", "", ""};
  for (const slam::LoopClosureEvent& e : slam.loop_closure_events()) {
    run.loop_closures += JsonLine()
                             .Int("t_us", e.time_us)
                             .Int("old_map", e.old_map)
                             .Int("new_map", e.new_map)
                             .Num("inlier_fraction", e.inlier_fraction)
                             .Num("chi2", e.chi2)
                             .Bool("accepted", e.accepted)
                             .Str("reason", e.reason)
                             .Finish();
  }
  run.summary = JsonLine()
                    .Int("scans", st.scans)
                    .Int("matched", st.matched)
                    .Int("fallbacks", st.fallbacks)
                    .Int("degenerate", st.degenerate)
                    .Int("relocalizations", st.relocalizations)  // laser only: wide re-searches ...
                    .Int("relocalized", st.relocalized)          // ... and those that matched
                    .Int("local_maps", st.local_maps)
                    .Int("loop_candidates", st.loop_candidates)
                    .Int("loop_closures", st.loop_closures)
                    .Int("optimizations", st.optimizations)
                    .Bool("use_odometry", params.use_odometry)
                    .Bool("loop_closure", params.loop_closure.enabled)
                    .Finish();
  return run;
}

Status WriteGrid(const LoadedLog& log, int laser_id, const std::vector<StampedPose>& trajectory, const std::string& dir) {
  const SensorInfo* laser = log.sensors.Find(static_cast<std::uint16_t>(laser_id));
  std::vector<slam::PosedScan> posed;
  std::size_t k = 0;
  for (const Frame& frame : log.frames) {
    const auto* s = std::get_if<LaserScan>(&frame.data);
    if (s == nullptr || s->sensor_id != laser_id || k >= trajectory.size()) continue;
    posed.push_back({trajectory[k++].T_map_base, s, laser->T_base_sensor});
  }
  Outcome<GridImage> grid = slam::RenderOccupancyGrid(posed, slam::OccupancyGridParams{});
  if (!grid.ok()) return grid.error();
  if (Status s = WriteFileAtomic(dir + "/map.pgm", PgmBytes(grid.value()))) return s;
  if (Status s = WriteFileAtomic(dir + "/map.yaml", MapServerYaml(grid.value(), "map.pgm"))) return s;
  Outcome<std::string> png = PngBytes(grid.value());
  if (!png.ok()) return png.error();
  return WriteFileAtomic(dir + "/map.png", png.value());
}

#ifdef ADIT_HAVE_MAPPING
// The 2-D SLAM pose at time t, interpolated between the trajectory's poses (one per
// horizontal scan; clamped at its ends), placed in 3-D at z = 0 and level: the pose of the
// 3-D products when the log has no vertical laser (VolumetricPoses below).
Eigen::Isometry3d PoseAt(const std::vector<StampedPose>& trajectory, TimeUs t) {
  auto after = std::lower_bound(trajectory.begin(), trajectory.end(), t,
                                [](const StampedPose& p, TimeUs time) { return p.time_us < time; });
  Pose2 pose;
  if (after == trajectory.begin()) {
    pose = after->T_map_base;
  } else if (after == trajectory.end()) {
    pose = trajectory.back().T_map_base;
  } else {
    const StampedPose& a = *(after - 1);
    const StampedPose& b = *after;
    const double f = static_cast<double>(t - a.time_us) / static_cast<double>(b.time_us - a.time_us);
    pose.x_m = a.T_map_base.x_m + f * (b.T_map_base.x_m - a.T_map_base.x_m);
    pose.y_m = a.T_map_base.y_m + f * (b.T_map_base.y_m - a.T_map_base.y_m);
    pose.yaw_rad = WrapAngle(a.T_map_base.yaw_rad + f * WrapAngle(b.T_map_base.yaw_rad - a.T_map_base.yaw_rad));
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(pose.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(pose.x_m, pose.y_m, 0.0);
  return T;
}

// Where the 3-D products are placed: vertical SLAM's track when the log has a vertical laser
// (and this build has vertical SLAM), else the 2-D trajectory at z = 0, level.
struct VolumetricPoses {
  const std::vector<StampedPose>* trajectory = nullptr;
#ifdef ADIT_HAVE_VERTICAL_SLAM
  std::vector<slam::StampedPose3> track;  // empty: not used
#endif
  std::string source;  // the products' pose_source

  Eigen::Isometry3d At(TimeUs t) const {
#ifdef ADIT_HAVE_VERTICAL_SLAM
    if (!track.empty()) return slam::TrackPoseAt(track, t);
#endif
    return PoseAt(*trajectory, t);
  }
};

// Runs vertical SLAM over the log (after the 2-D pass, with its trajectory as the horizontal
// estimate) when there is a vertical laser; progress on stderr. `odom_id` < 0: the forward
// distance comes from the 2-D estimate too. A failure falls back to z = 0 and says so.
VolumetricPoses MakeVolumetricPoses(const LoadedLog& log, const std::vector<StampedPose>& trajectory, int laser_id,
                                    int odom_id, const std::string& horizontal_name, bool quiet) {
  VolumetricPoses poses;
  poses.trajectory = &trajectory;
  poses.source = horizontal_name + ", z = 0, level (no vertical laser)";
  const int vertical_id = FirstSensor(log.sensors, SensorKind::kLaserVertical);
  if (vertical_id < 0) return poses;
#ifdef ADIT_HAVE_VERTICAL_SLAM
  slam::VerticalTrackInput input;
  input.sensors = &log.sensors;
  input.frames = &log.frames;
  input.horizontal = &trajectory;
  input.horizontal_laser_id = laser_id;
  input.vertical_laser_id = vertical_id;
  input.odometry_id = odom_id;
  const Clock::time_point start = Clock::now();
  if (!quiet) {
    input.progress = [start](std::size_t done, std::size_t total) {
      std::fprintf(stderr, "adit map: vertical SLAM %zu of %zu scans, %.1f s\n", done, total, SecondsSince(start));
    };
  }
  Outcome<slam::VerticalTrack> track = slam::TrackVertical(input);
  if (!track.ok()) {
    std::fprintf(stderr, "adit map: 3-D map at z = 0: %s\n", track.error().message.c_str());
    poses.source = horizontal_name + ", z = 0, level (vertical SLAM failed: " + track.error().message + ")";
    return poses;
  }
  const slam::VerticalSlamStats& st = track.value().stats;
  if (!track.value().first_failure.empty()) {
    std::fprintf(stderr, "adit map: vertical SLAM: %lld of %lld scans not used, first at %s\n",
                 static_cast<long long>(st.failures), static_cast<long long>(st.scans),
                 track.value().first_failure.c_str());
  }
  poses.source = std::string("vertical SLAM (z, pitch; forward distance from ") +
                 (track.value().forward_from_odometry ? "odometry" : horizontal_name) + ", lateral and yaw from " +
                 horizontal_name + "; " + std::to_string(st.matched) + " of " + std::to_string(st.scans) +
                 " vertical scans matched)";
  poses.track = std::move(track.value().poses);
#else
  (void)laser_id, (void)odom_id, (void)quiet;
  poses.source = horizontal_name + ", z = 0, level (this build has no vertical SLAM)";
#endif
  return poses;
}

// The volumetric products, when the log has a laser for them; adds "volumetric" to
// *summary (one JSON object line). Scans the map refuses are counted and the first reason
// printed; a product that cannot be made (no faces) is named on stderr, not written empty.
Status WriteVolumetric(const LoadedLog& log, const std::vector<StampedPose>& trajectory, int laser_id, int odom_id,
                       const std::string& horizontal_name, bool quiet, const std::string& dir, std::string* summary) {
  bool any = false;
  for (const SensorInfo& s : log.sensors.sensors) any = any || mapping::IsVolumetricLaser(s.kind);
  if (!any || trajectory.empty()) return std::nullopt;
  VolumetricPoses poses = MakeVolumetricPoses(log, trajectory, laser_id, odom_id, horizontal_name, quiet);
  Outcome<mapping::VolumetricMap> made = mapping::VolumetricMap::Create(mapping::MappingParams{});
  if (!made.ok()) return made.error();
  mapping::VolumetricMap& map = made.value();
  std::int64_t refused = 0;
  for (const Frame& frame : log.frames) {
    const LaserScan* scan = std::get_if<LaserScan>(&frame.data);
    double tilt_rad = 0.0;
    if (const auto* tilt = std::get_if<TiltScan>(&frame.data)) scan = &tilt->scan, tilt_rad = tilt->tilt_rad;
    if (scan == nullptr) continue;
    const SensorInfo* sensor = log.sensors.Find(scan->sensor_id);
    if (sensor == nullptr || !mapping::IsVolumetricLaser(sensor->kind)) continue;
    if (Status st = map.AddScan(frame.time_us, *scan, tilt_rad, *sensor, poses.At(frame.time_us))) {
      if (refused++ == 0) std::fprintf(stderr, "adit map: 3-D map skips %s\n", st->message.c_str());
    }
  }
  const mapping::MapProducts p = mapping::MakeProducts(map, poses.source);
  for (const std::string& why : p.missing) std::fprintf(stderr, "adit map: not written: %s\n", why.c_str());
  if (p.cloud_ply) {
    if (Status st = WriteFileAtomic(dir + "/cloud.ply", *p.cloud_ply)) return st;
  }
  if (p.mesh_ply) {
    if (Status st = WriteFileAtomic(dir + "/mesh.ply", *p.mesh_ply)) return st;
  }
  if (Status st = WriteFileAtomic(dir + "/sections.csv", p.sections_csv)) return st;
  if (Status st = WriteFileAtomic(dir + "/elevation.csv", p.elevation_csv)) return st;
  // summary is one finished JSON object line: the object goes in before its closing brace.
  if (summary->size() >= 2 && summary->compare(summary->size() - 2, 2, "}\n") == 0) {
    std::string object = p.summary_json;
    object.insert(object.size() - 1, ",\"refused_scans\":" + std::to_string(refused));
    summary->insert(summary->size() - 2, ",\"volumetric\":" + object);
  }
  std::printf("adit map: 3-D: %lld scans, %lld sections, %zu mesh faces, void volume %.1f m^3\n",
              static_cast<long long>(map.stats().scans), static_cast<long long>(map.stats().sections),
              map.mesh().faces.size(), p.void_volume_m3);
  return std::nullopt;
}
#endif

int Fail(const std::string& message, int code) {
  std::fprintf(stderr, "adit: %s\n", message.c_str());
  return code;
}

// `--laser-mount X,Y,YAW`: three finite numbers; z, roll and pitch stay the log's. For logs
// whose recorded mount is wrong (docs/results.md, session 12: fr079's tf says 0.04 m forward;
// its odometry against its laser-only motion in turns says 0.00).
Status ParseMount2d(const std::string& text, MountPose* mount) {
  double v[3];
  const char* p = text.c_str();
  for (int i = 0; i < 3; ++i) {
    char* end = nullptr;
    v[i] = std::strtod(p, &end);
    const char want = i < 2 ? ',' : '\0';
    if (end == p || *end != want || !std::isfinite(v[i])) return Error{"--laser-mount " + text + ": expected X,Y,YAW (m, m, rad)"};
    p = end + (i < 2 ? 1 : 0);
  }
  mount->x_m = v[0];
  mount->y_m = v[1];
  mount->yaw_rad = v[2];
  return std::nullopt;
}

// `--refine-param NAME=VALUE` (NAME dotted through groups, as `adit params print` shows).
Status SetParam(ParamGroup* group, const std::string& assignment) {
  const std::size_t eq = assignment.find('=');
  if (eq == std::string::npos) return Error{"--refine-param " + assignment + ": expected NAME=VALUE"};
  std::string name = assignment.substr(0, eq);
  const std::string value = assignment.substr(eq + 1);
  for (std::size_t dot = name.find('.'); dot != std::string::npos; dot = name.find('.')) {
    const std::string head = name.substr(0, dot);
    ParamGroup* sub = nullptr;
    for (ParamGroup& g : group->groups) sub = g.key == head ? &g : sub;
    if (sub == nullptr) return Error{"--refine-param " + assignment + ": no group " + head};
    group = sub;
    name = name.substr(dot + 1);
  }
  for (ParamField& f : group->fields) {
    if (f.key != name) continue;
    char* end = nullptr;
    if (f.type == ParamType::kBool) {
      if (value != "true" && value != "false") return Error{"--refine-param " + assignment + ": expected true or false"};
      *static_cast<bool*>(f.value) = value == "true";
      return std::nullopt;
    }
    if (f.type == ParamType::kInt64) {
      const long long v = std::strtoll(value.c_str(), &end, 10);
      if (value.empty() || *end != '\0') return Error{"--refine-param " + assignment + ": expected an integer"};
      *static_cast<std::int64_t*>(f.value) = v;
      return std::nullopt;
    }
    const double v = std::strtod(value.c_str(), &end);
    if (value.empty() || *end != '\0') return Error{"--refine-param " + assignment + ": expected a number"};
    *static_cast<double*>(f.value) = v;
    return std::nullopt;
  }
  return Error{"--refine-param " + assignment + ": no parameter " + name};
}

// Scan-level refinement of run->trajectory (slam/scan_refinement.h); its counts go into the
// summary as "scan_refinement".
void RefineRun(const LoadedLog& log, int laser_id, const slam::ScanRefinementParams& params, bool quiet, MapRun* run) {
  const SensorInfo* laser = log.sensors.Find(static_cast<std::uint16_t>(laser_id));
  std::vector<slam::RefinementScan> scans;
  scans.reserve(run->trajectory.size());
  for (const Frame& frame : log.frames) {
    const auto* s = std::get_if<LaserScan>(&frame.data);
    if (s != nullptr && s->sensor_id == laser_id) scans.push_back({s, laser->T_base_sensor});
  }
  if (scans.size() != run->trajectory.size()) return;  // --odometry-only with odd logs: nothing to refine
  const Clock::time_point start = Clock::now();
  slam::ScanRefinementResult refined = slam::RefineScans(run->trajectory, scans, params);
  const slam::ScanRefinementStats& st = refined.stats;
  if (!quiet) {
    std::fprintf(stderr,
                 "adit map: scan refinement: %lld key scans, %lld pairs matched, %lld edges (%lld kept), rejected "
                 "%lld match / %lld inliers / %lld correction, mean change %.4f m %.4f rad, LM %lld its %lld reweightings, %s, %.2f s\n",
                 static_cast<long long>(st.key_scans), static_cast<long long>(st.candidates),
                 static_cast<long long>(st.cross_edges), static_cast<long long>(st.cross_accepted),
                 static_cast<long long>(st.rejected_match), static_cast<long long>(st.rejected_inliers),
                 static_cast<long long>(st.rejected_correction), st.mean_correction_m, st.mean_correction_rad,
                 static_cast<long long>(st.optimizer_iterations), static_cast<long long>(st.reweightings),
                 st.applied ? "applied" : (st.failure.empty() ? "not applied" : st.failure.c_str()), SecondsSince(start));
  }
  const std::string object = JsonLine()
                                 .Int("key_scans", st.key_scans)
                                 .Int("candidates", st.candidates)
                                 .Int("cross_edges", st.cross_edges)
                                 .Int("cross_accepted", st.cross_accepted)
                                 .Int("cloud_points", st.cloud_points)
                                 .Num("mean_correction_m", st.mean_correction_m)
                                 .Num("mean_correction_rad", st.mean_correction_rad)
                                 .Bool("applied", st.applied)
                                 .Str("failure", st.failure)
                                 .Finish();
  std::string& summary = run->summary;
  if (summary.size() >= 2 && summary.compare(summary.size() - 2, 2, "}\n") == 0) {
    summary.insert(summary.size() - 2, ",\"scan_refinement\":" + object.substr(0, object.size() - 1));
  }
  run->trajectory = std::move(refined.trajectory);
  for (const slam::CrossEdgeRecord& e : refined.cross_edges) {
    run->refinement_edges += JsonLine()
                                 .Int("from_us", e.from_us)
                                 .Int("to_us", e.to_us)
                                 .Num("correction_m", e.correction_m)
                                 .Num("correction_rad", e.correction_rad)
                                 .Num("inlier_fraction", e.inlier_fraction)
                                 .Bool("degenerate", e.degenerate)
                                 .Finish();
  }
}

}  // namespace

int RunMap(const MapArgs& args) {
  const Clock::time_point start = Clock::now();
  // Params first: a bad file fails before the (long) log load and before DIR is made.
  Outcome<MapParams> map_params = LoadMapParams(args.params_path);
  if (!map_params.ok()) return Fail(map_params.error().message, 1);
  // So is a bad --refine-param. The flags override the file's scan_refinement.enabled.
  slam::ScanRefinementParams refine = map_params.value().refinement;
  const bool refine_scans =
      !args.no_refine_scans && (map_params.value().refine_scans || args.refine_scans || !args.refine_params.empty());
  ParamGroup refine_tree = DescribeParams(refine, "scan_refinement");
  for (const std::string& a : args.refine_params) {
    if (Status s = SetParam(&refine_tree, a)) return Fail(s->message, 1);
  }
  if (std::string why; !refine.IsValid(&why)) return Fail(why, 1);
  // And a bad --laser-mount.
  std::optional<MountPose> laser_mount;
  if (!args.laser_mount.empty()) {
    laser_mount.emplace();
    if (Status s = ParseMount2d(args.laser_mount, &*laser_mount)) return Fail(s->message, 1);
  }
  Outcome<LoadedLog> log = LoadLog(args.log);
  if (!log.ok()) return Fail(log.error().message, 1);
  const int laser_id = FirstSensor(log.value().sensors, SensorKind::kLaserHorizontal);
  const int odom_id = FirstSensor(log.value().sensors, SensorKind::kOdometry);
  if (laser_id < 0) return Fail(args.log + ": no horizontal laser in the sensor table", 1);
  if (laser_mount) {
    for (SensorInfo& sensor : log.value().sensors.sensors) {
      if (sensor.id != laser_id) continue;
      sensor.T_base_sensor.x_m = laser_mount->x_m;
      sensor.T_base_sensor.y_m = laser_mount->y_m;
      sensor.T_base_sensor.yaw_rad = laser_mount->yaw_rad;
    }
  }
  if (::mkdir(args.out_dir.c_str(), 0755) != 0 && errno != EEXIST) {
    return Fail(args.out_dir + ": cannot create: " + std::strerror(errno), 2);
  }
  const double load_s = SecondsSince(start);
  const Clock::time_point slam_start = Clock::now();
  MapRun run;
  if (args.odometry_only) {
    if (odom_id < 0) return Fail(args.log + ": --odometry-only, but the log has no odometry", 1);
    run.trajectory = OdometryAtScans(log.value(), laser_id, odom_id);
    run.summary = JsonLine().Int("scans", static_cast<std::int64_t>(run.trajectory.size())).Str("mode", "odometry_only").Finish();
  } else {
    slam::Slam2dParams params = map_params.value().core.slam;
    // The flags can only switch off what the params file (or the default) switched on.
    params.use_odometry = params.use_odometry && !args.no_odometry && odom_id >= 0;
    params.loop_closure.enabled = params.loop_closure.enabled && !args.no_loop_closure;
    run = RunSlam(log.value(), laser_id, odom_id, params, args.quiet);
    if (refine_scans) RefineRun(log.value(), laser_id, refine, args.quiet, &run);
  }
  const double slam_s = SecondsSince(slam_start);
#ifdef ADIT_HAVE_MAPPING
  // The forward distance of the 3-D pose comes from odometry unless the run was told not to
  // use it (slam/vertical_slam_track.h says why).
  const int odom_for_3d = args.no_odometry ? -1 : odom_id;
  const std::string horizontal_name = args.odometry_only ? "odometry" : "slam2d";
  if (Status s = WriteVolumetric(log.value(), run.trajectory, laser_id, odom_for_3d, horizontal_name, args.quiet,
                                 args.out_dir, &run.summary)) {
    return Fail(s->message, 2);
  }
#endif
  if (Status s = WriteFileAtomic(args.out_dir + "/trajectory.tum", TumText(run.trajectory))) return Fail(s->message, 2);
  if (!run.graph.vertices.empty()) {
    const std::string g2o = slam::WritePoseGraph(run.graph, slam::GraphFormat::kG2o);
    if (Status s = WriteFileAtomic(args.out_dir + "/graph.g2o", g2o)) return Fail(s->message, 2);
  }
  if (Status s = WriteFileAtomic(args.out_dir + "/summary.json", run.summary)) return Fail(s->message, 2);
  if (Status s = WriteFileAtomic(args.out_dir + "/loop_closures.jsonl", run.loop_closures)) return Fail(s->message, 2);
  if (refine_scans && !args.odometry_only) {
    if (Status s = WriteFileAtomic(args.out_dir + "/scan_edges.jsonl", run.refinement_edges)) return Fail(s->message, 2);
  }
  const Clock::time_point grid_start = Clock::now();
  if (!args.no_grid) {
    if (Status s = WriteGrid(log.value(), laser_id, run.trajectory, args.out_dir)) return Fail(s->message, 2);
  }
#ifdef ADIT_HAVE_RENDER
  // DIR/report.md with its pictures (docs/render.md): trajectory on the map, 3-D view, hashes.
  render::ReportRequest report = render::FindReportInputs(args.out_dir);
  report.title = "adit map " + std::filesystem::path(args.log).filename().string();
  if (Status s = render::WriteMissionReport(report)) return Fail(s->message, 2);
#endif
  std::printf("adit map: %zu scans; load %.2f s, mapping %.2f s, grid %.2f s, total %.2f s wall\n",
              run.trajectory.size(), load_s, slam_s, SecondsSince(grid_start), SecondsSince(start));
  std::fputs(run.summary.c_str(), stdout);
  return 0;
}

}  // namespace adit::cli
