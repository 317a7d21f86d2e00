#include "mapping/volumetric_map.h"

#include <cmath>
#include <utility>

namespace adit::mapping {
namespace {

std::string ScanName(TimeUs time_us, const SensorInfo& sensor) {
  return "scan of sensor " + std::to_string(sensor.id) + " '" + sensor.name + "' at t=" + std::to_string(time_us) + " us";
}

}  // namespace

bool IsVolumetricLaser(SensorKind kind) {
  return kind == SensorKind::kLaserUpward || kind == SensorKind::kLaserVertical || kind == SensorKind::kLaserTilt;
}

Outcome<VolumetricMap> VolumetricMap::Create(const MappingParams& params) {
  std::string why;
  if (!params.IsValid(&why)) return Error{"mapping parameters: " + why};
  return VolumetricMap(params);
}

// Step 1.
Status VolumetricMap::Check(TimeUs time_us, const LaserScan& scan, const SensorInfo& sensor,
                            const Eigen::Isometry3d& T_map_base) const {
  const std::string name = ScanName(time_us, sensor);
  if (!IsVolumetricLaser(sensor.kind)) {
    return Error{name + ": a " + SensorKindName(sensor.kind) + " is not mapped in 3-D (upward, vertical and tilt lasers are)"};
  }
  if (!T_map_base.matrix().allFinite()) return Error{name + ": the vehicle pose is not finite"};
  if (scan.ranges_m.empty()) return Error{name + ": the scan has no beams"};
  if (!std::isfinite(scan.angle_min_rad) || !std::isfinite(scan.angle_increment_rad) || !std::isfinite(scan.range_max_m)) {
    return Error{name + ": the scan's angles or range_max are not finite"};
  }
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const float r = scan.ranges_m[i];
    if (!std::isfinite(r) || r < 0.0f) return Error{name + ": beam " + std::to_string(i) + " has range " + std::to_string(r)};
  }
  return std::nullopt;
}

bool VolumetricMap::Moved(std::map<std::uint16_t, Eigen::Vector3d>* last, std::uint16_t id, const Eigen::Vector3d& p,
                          double spacing_m) {
  auto it = last->find(id);
  if (it != last->end() && (p - it->second).norm() < spacing_m) return false;
  (*last)[id] = p;
  return true;
}

// Step 5.
void VolumetricMap::AdvanceRoute(const Eigen::Isometry3d& T_map_base) {
  // The odometer moves in steps of at least kRouteStep_m: an estimated pose jitters by
  // millimetres at 75 Hz, and summing the jitter would make a standing vehicle drive.
  constexpr double kRouteStep_m = 0.05;
  const Eigen::Vector3d p = T_map_base.translation();
  if (!last_base_) {
    last_base_ = p;
  } else if ((p - *last_base_).norm() >= kRouteStep_m) {
    route_m_ += (p - *last_base_).norm();
    last_base_ = p;
  } else if (!elevation_.empty()) {
    return;
  }
  if (route_m_ < next_elevation_m_) return;
  ElevationSample s{route_m_, p, 0.0};
  if (!elevation_.empty()) {
    const Eigen::Vector3d d = p - elevation_.back().position_m;
    const double run_m = std::hypot(d.x(), d.y());
    s.grade_pct = run_m > 0.0 ? 100.0 * d.z() / run_m : 0.0;
  }
  elevation_.push_back(s);
  while (next_elevation_m_ <= route_m_) next_elevation_m_ += params_.products.elevation_step_m;
}

// The slab between this section and the last one joins the plan void grid, under the rules
// of the section sum (mapping/void_volume.h): a section without an area breaks the chain,
// and sections farther apart than ring_gap_max_m (a dropout) are not joined.
void VolumetricMap::AddToPlanVoid(const CrossSection& section, const Eigen::Isometry3d& T_base_sensor) {
  if (section.area_m2 <= 0.0) {
    last_profile_ = ColumnProfile{};
    return;
  }
  const Eigen::Isometry3d T_base_map = section.T_map_base.inverse();
  std::vector<Eigen::Vector2d> ring_base_yz;
  ring_base_yz.reserve(section.ring_map_m.size());
  for (std::size_t i = 0; i < section.ring_map_m.size(); ++i) {
    if (!section.valid[i]) continue;
    const Eigen::Vector3d p = T_base_map * section.ring_map_m[i];
    ring_base_yz.emplace_back(p.y(), p.z());
  }
  ColumnProfile profile =
      MakeColumnProfile(ring_base_yz, T_base_sensor.translation().x(), section.T_map_base, kPlanVoidSample_m);
  if (!last_profile_.empty() && (section.origin_map_m - last_profile_origin_).norm() <= params_.mesh.ring_gap_max_m) {
    plan_void_.AddSlab(last_profile_, profile);
  }
  last_profile_ = std::move(profile);
  last_profile_origin_ = section.origin_map_m;
}

Status VolumetricMap::AddScan(TimeUs time_us, const LaserScan& scan, double tilt_rad, const SensorInfo& sensor,
                              const Eigen::Isometry3d& T_map_base) {
  if (Status s = Check(time_us, scan, sensor, T_map_base)) return s;
  if (!std::isfinite(tilt_rad)) return Error{ScanName(time_us, sensor) + ": the tilt angle is not finite"};
  AdvanceRoute(T_map_base);
  const Eigen::Isometry3d T_base_sensor = MountIsometry(sensor.T_base_sensor);
  const Eigen::Isometry3d T_map_sensor = T_map_base * T_base_sensor;
  const Eigen::Vector3d origin = T_map_sensor.translation();
  // Step 2: every beam, hit or not; a beam without a valid return (0) says nothing.
  beams_.clear();
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const double r = scan.ranges_m[i];
    if (!(r > 0.0)) continue;
    const bool hit = r < scan.range_max_m;
    const Eigen::Vector3d dir = BeamDirection(scan.angle_min_rad + static_cast<double>(i) * scan.angle_increment_rad, tilt_rad);
    beams_.push_back({T_map_sensor * (r * dir), hit});
  }
  stats_.beams += voxels_.InsertScan(origin, beams_);
  ++stats_.scans;
  // Step 3.
  if (sensor.kind == SensorKind::kLaserTilt || Moved(&last_cloud_origin_, sensor.id, origin, params_.products.cloud_spacing_m)) {
    for (const MapBeam& b : beams_) {
      if (b.hit) cloud_.points_m.push_back(b.end_m);
    }
    ++stats_.cloud_scans;
  }
  // Step 4.
  if (sensor.kind == SensorKind::kLaserTilt || !IsCrossPlane(T_base_sensor, params_.mesh.plane_angle_max_rad)) {
    return std::nullopt;
  }
  if (!Moved(&last_ring_origin_, sensor.id, origin, params_.mesh.ring_spacing_m)) return std::nullopt;
  CrossSection section = MakeCrossSection(time_us, scan, T_base_sensor, T_map_base, route_m_);
  mesh_.Add(section);
  if (!section_sensor_ && section.area_m2 > 0.0) section_sensor_ = sensor.id;
  if (section_sensor_ && *section_sensor_ == sensor.id) AddToPlanVoid(section, T_base_sensor);
  // The ring now lives in the mesh; a section keeps only its measures (a 1.5 km drift keeps
  // 15 000 sections: their rings would be 100 MB).
  section.ring_map_m = {};
  section.valid = {};
  if (section_sensor_ && *section_sensor_ == sensor.id) {
    sections_.push_back(std::move(section));
    ++stats_.sections;
  }
  return std::nullopt;
}

}  // namespace adit::mapping
