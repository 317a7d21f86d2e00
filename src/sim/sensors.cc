#include "sim/sensors.h"

#include <algorithm>
#include <cmath>

#include "base/beam_table.h"
#include "sim/ray_cast.h"

namespace adit::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

template <class Fail>
bool CheckLaser(const LaserParams& p, Fail&& fail) {
  if (!(p.beams >= 2 && p.beams <= 10000)) return fail("laser.beams must be in [2, 10000]");
  if (!(p.fov_rad > 0 && p.fov_rad <= 2 * kPi)) return fail("laser.fov_rad must be in (0, 2 pi]");
  if (!(p.period_us >= 1000 && p.period_us <= 10000000)) return fail("laser.period_us must be in [1000, 1e7]");
  if (!(p.range_sigma_m >= 0 && p.range_sigma_m <= 1)) return fail("laser.range_sigma_m must be in [0, 1]");
  if (!(p.range_max_m > 0 && p.range_max_m <= 1000)) return fail("laser.range_max_m must be in (0, 1000]");
  return true;
}

auto Failer(std::string* why) {
  return [why](const char* text) {
    if (why != nullptr) *why = text;
    return false;
  };
}

}  // namespace

bool LaserParams::IsValid(std::string* why) const { return CheckLaser(*this, Failer(why)); }

bool TiltParams::IsValid(std::string* why) const {
  auto fail = Failer(why);
  if (!CheckLaser(laser, fail)) return false;
  if (!(tilt_steps >= 1 && tilt_steps <= 10000)) return fail("tilt.tilt_steps must be in [1, 10000]");
  if (!(tilt_min_rad >= -kPi / 2 && tilt_max_rad <= kPi / 2 && tilt_min_rad <= tilt_max_rad)) {
    return fail("tilt.tilt_min_rad <= tilt_max_rad, both in [-pi/2, pi/2]");
  }
  return true;
}

bool OdometryParams::IsValid(std::string* why) const {
  auto fail = Failer(why);
  if (!(distance_sigma_m_per_sqrt_m >= 0 && distance_sigma_m_per_sqrt_m <= 1)) return fail("odometry.distance_sigma_m_per_sqrt_m must be in [0, 1]");
  if (!(yaw_sigma_rad_per_sqrt_m >= 0 && yaw_sigma_rad_per_sqrt_m <= 1)) return fail("odometry.yaw_sigma_rad_per_sqrt_m must be in [0, 1]");
  if (!(period_us >= 1000 && period_us <= 10000000)) return fail("odometry.period_us must be in [1000, 1e7]");
  return true;
}

bool GasSensorParams::IsValid(std::string* why) const {
  auto fail = Failer(why);
  if (!(ch4_sigma_pct >= 0 && ch4_sigma_pct <= 5)) return fail("gas.ch4_sigma_pct must be in [0, 5]");
  if (!(o2_sigma_pct >= 0 && o2_sigma_pct <= 5)) return fail("gas.o2_sigma_pct must be in [0, 5]");
  if (!(co_sigma_ppm >= 0 && co_sigma_ppm <= 100)) return fail("gas.co_sigma_ppm must be in [0, 100]");
  if (!(period_us >= 1000 && period_us <= 100000000)) return fail("gas.period_us must be in [1000, 1e8]");
  return true;
}

Isometry3 MountToIsometry(const MountPose& m) {
  Isometry3 T = Isometry3::Identity();
  T.linear() = (Eigen::AngleAxisd(m.yaw_rad, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(m.pitch_rad, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(m.roll_rad, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(m.x_m, m.y_m, m.z_m);
  return T;
}

MountPose DefaultMount(SensorKind kind) {
  MountPose m;
  switch (kind) {
    case SensorKind::kLaserHorizontal:  // front bumper, scan plane level
      m.x_m = 1.0, m.z_m = 0.5;
      break;
    case SensorKind::kLaserVertical:  // front bumper, plane rolled 90 deg: beams sweep floor-ahead-roof
      m.x_m = 1.0, m.z_m = 0.7, m.roll_rad = kPi / 2;
      break;
    case SensorKind::kLaserUpward:  // deck, plane across the drift, centred on the roof
      m.z_m = 1.0, m.pitch_rad = -kPi / 2;
      break;
    case SensorKind::kLaserTilt:  // front of the deck, nodding about its y axis
      m.x_m = 0.9, m.z_m = 0.9;
      break;
    default:
      break;
  }
  return m;
}

Isometry3 VehiclePose3(const World& world, const Pose2& T_world_base, double length_m, double width_m) {
  const double c = std::cos(T_world_base.yaw_rad), s = std::sin(T_world_base.yaw_rad);
  auto floor_at = [&](double fwd, double left) {
    double z = 0.0;
    world.FloorAt(T_world_base.x_m + c * fwd - s * left, T_world_base.y_m + s * fwd + c * left, &z);
    return z;
  };
  const double z = floor_at(0, 0);
  // Nose up (front higher) is a negative pitch about y; left side up is a positive roll.
  const double pitch = -std::atan2(floor_at(0.5 * length_m, 0) - floor_at(-0.5 * length_m, 0), length_m);
  const double roll = std::atan2(floor_at(0, 0.5 * width_m) - floor_at(0, -0.5 * width_m), width_m);
  MountPose pose{T_world_base.x_m, T_world_base.y_m, z, roll, pitch, T_world_base.yaw_rad};
  return MountToIsometry(pose);
}

double BeamRange(const World& world, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                 double range_max_m) {
  const RayHit3 hit = CastRay3(world, origin, direction, range_max_m);
  if (hit.kind == HitKind::kNone) return range_max_m;
  if (hit.material == Material::kNoReturn) return 0.0;
  if (hit.material != Material::kSpecular) return hit.t;
  // Mirror once; start a hair off the surface so the reflected ray does not re-hit it.
  const Eigen::Vector3d p = origin + hit.t * direction;
  const Eigen::Vector3d mirrored = direction - 2.0 * direction.dot(hit.normal) * hit.normal;
  const double eps = 1e-9;
  const RayHit3 second = CastRay3(world, p + eps * mirrored, mirrored, range_max_m - hit.t);
  if (second.kind == HitKind::kNone || second.material == Material::kSpecular) return range_max_m;
  if (second.material == Material::kNoReturn) return 0.0;
  return hit.t + eps + second.t;
}

LaserScan SimulateScan(const World& world, const Isometry3& T_world_sensor, const LaserParams& params,
                       std::uint16_t sensor_id, Rng& rng, double tilt_rad) {
  LaserScan scan;
  scan.sensor_id = sensor_id;
  scan.angle_min_rad = -0.5 * params.fov_rad;
  scan.angle_increment_rad = params.fov_rad / static_cast<double>(params.beams - 1);
  scan.range_max_m = static_cast<float>(params.range_max_m);
  scan.ranges_m.resize(static_cast<std::size_t>(params.beams));
  const Eigen::Matrix3d R = T_world_sensor.linear() *
                            Eigen::AngleAxisd(tilt_rad, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d origin = T_world_sensor.translation();
  const BeamTable& beams = BeamCosSin(scan.angle_min_rad, scan.angle_increment_rad, static_cast<std::size_t>(params.beams));
  const double below_max_m = std::nextafter(params.range_max_m, 0.0);  // once per scan, not per beam
  for (std::int64_t i = 0; i < params.beams; ++i) {
    const std::size_t b = static_cast<std::size_t>(i);
    const Eigen::Vector3d d = R * Eigen::Vector3d(beams.cos_a[b], beams.sin_a[b], 0.0);
    double r = BeamRange(world, origin, d, params.range_max_m);
    // Noise only on real returns: "no return" and "out of range" are flags, not distances.
    if (r > 0.0 && r < params.range_max_m) {
      r = std::clamp(r + params.range_sigma_m * rng.Gaussian(), 1e-3, below_max_m);
    }
    scan.ranges_m[static_cast<std::size_t>(i)] = static_cast<float>(r);
  }
  return scan;
}

std::vector<Frame> SimulateTiltSweep(const World& world, const Isometry3& T_world_sensor,
                                     const TiltParams& params, std::uint16_t sensor_id, TimeUs time_us,
                                     Rng& rng) {
  std::vector<Frame> frames;
  frames.reserve(static_cast<std::size_t>(params.tilt_steps));
  for (std::int64_t k = 0; k < params.tilt_steps; ++k) {
    const double f = params.tilt_steps > 1 ? static_cast<double>(k) / static_cast<double>(params.tilt_steps - 1) : 0.0;
    const double tilt = params.tilt_min_rad + f * (params.tilt_max_rad - params.tilt_min_rad);
    TiltScan line;
    line.scan = SimulateScan(world, T_world_sensor, params.laser, sensor_id, rng, tilt);
    line.tilt_rad = tilt;
    frames.push_back(Frame{time_us + k * params.laser.period_us, std::move(line)});
  }
  return frames;
}

Odometry OdometryModel::Update(const Pose2& T_world_prev, const Pose2& T_world_now, const OdometryBias& bias,
                               Rng& rng) {
  const Pose2 delta = Between(T_world_prev, T_world_now);
  const double distance = std::hypot(delta.x_m, delta.y_m);
  // Random walk in distance: the variance of the error grows linearly with the distance.
  const double root = std::sqrt(distance);
  const double scale = 1.0 + bias.scale +
                       (distance > 0 ? params_.distance_sigma_m_per_sqrt_m * root * rng.Gaussian() / distance : 0.0);
  const double yaw_error = params_.yaw_sigma_rad_per_sqrt_m * root * rng.Gaussian() + bias.yaw_rad_per_m * distance;
  const Pose2 measured{delta.x_m * scale, delta.y_m * scale, delta.yaw_rad + yaw_error};
  T_odom_base_ = T_odom_base_ * measured;
  return Odometry{sensor_id_, T_odom_base_.x_m, T_odom_base_.y_m, T_odom_base_.yaw_rad};
}

GasReading GasField::At(const Point2& p) const {
  GasReading g;
  g.ch4_pct = ch4_pct;
  g.o2_pct = o2_pct;
  g.co_ppm = co_ppm;
  for (const GasPocket& pocket : pockets) {
    const double dx = p.x_m - pocket.center.x_m, dy = p.y_m - pocket.center.y_m;
    const double w = std::exp(-(dx * dx + dy * dy) / (2.0 * pocket.sigma_m * pocket.sigma_m));
    g.ch4_pct += w * pocket.ch4_peak_pct;
    g.co_ppm += w * pocket.co_peak_ppm;
    g.o2_pct -= w * pocket.o2_drop_pct;
  }
  return g;
}

GasReading SimulateGas(const GasField& field, const Point2& position, const GasSensorParams& params,
                       std::uint16_t sensor_id, Rng& rng) {
  GasReading g = field.At(position);
  g.sensor_id = sensor_id;
  g.ch4_pct = std::clamp(g.ch4_pct + params.ch4_sigma_pct * rng.Gaussian(), 0.0, 100.0);
  g.o2_pct = std::clamp(g.o2_pct + params.o2_sigma_pct * rng.Gaussian(), 0.0, 100.0);
  g.co_ppm = std::max(0.0, g.co_ppm + params.co_sigma_ppm * rng.Gaussian());
  return g;
}

}  // namespace adit::sim
