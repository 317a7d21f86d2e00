// The volumetric map of issue 6: every upward, vertical and tilt-laser scan placed with the
// vehicle's full 3-D pose. One call per scan (AddScan), in log order:
//   1. Check the input: a finite pose, a laser the map takes, finite non-negative ranges.
//   2. Integrate the scan into the voxel map (mapping/voxel_map.h) -- every scan.
//   3. Keep its returns for the point cloud every cloud_spacing_m of sensor travel (every
//      line of a tilt sweep).
//   4. If the laser's plane stands across the vehicle (the upward laser), keep a
//      cross-section every ring_spacing_m of sensor travel and join it into the mesh
//      (mapping/section_mesh.h).
//   5. Advance the route distance and take an elevation sample every elevation_step_m.
// Products() then gives the volume, profiles and the PLY and CSV bytes (mapping/products.h).
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "base/error.h"
#include "base/frame.h"
#include "base/time.h"
#include "mapping/cross_section.h"
#include "mapping/mapping_params.h"
#include "mapping/mesh_types.h"
#include "mapping/plan_void.h"
#include "mapping/section_mesh.h"
#include "mapping/void_volume.h"
#include "mapping/voxel_map.h"

namespace adit::mapping {

struct VolumetricMapStats {
  std::int64_t scans = 0;          // integrated
  std::int64_t beams = 0;          // integrated into the voxel map
  std::int64_t sections = 0;       // kept cross-sections
  std::int64_t cloud_scans = 0;    // scans whose returns are in the cloud
};

// Whether the map takes scans of this laser (upward, vertical, tilt).
bool IsVolumetricLaser(SensorKind kind);

class VolumetricMap {
 public:
  // Errors name the invalid parameter.
  static Outcome<VolumetricMap> Create(const MappingParams& params);

  // Steps 1-5 for one scan at time_us; tilt_rad is the tilt line's angle (0 for fixed
  // lasers); T_map_base is the vehicle at the scan's time. An error names the scan and why;
  // the map is unchanged then.
  Status AddScan(TimeUs time_us, const LaserScan& scan, double tilt_rad, const SensorInfo& sensor,
                 const Eigen::Isometry3d& T_map_base);

  const VoxelMap& voxels() const { return voxels_; }
  const TriangleMesh& mesh() const { return mesh_.mesh(); }
  const PointCloud3& cloud() const { return cloud_; }
  // Kept cross-sections of the section sensor (the first cross-plane laser that gave one).
  const std::vector<CrossSection>& sections() const { return sections_; }
  const std::vector<ElevationSample>& elevation() const { return elevation_; }
  // The void swept by the sections as a plan grid of column heights (mapping/plan_void.h):
  // the union of the slabs, so a junction, a room or a drift driven twice counts once.
  const PlanVoidGrid& plan_void() const { return plan_void_; }
  static constexpr double kPlanVoidCell_m = 0.05;    // 5 cm plan cells
  // Lateral samples of a section's column profile: 2 cm, so the taper at a wall (one sample
  // wide, unbiased over one pass) adds at most 0.5 % to a 4 m drift seen twice.
  static constexpr double kPlanVoidSample_m = 0.02;
  const VolumetricMapStats& stats() const { return stats_; }
  const MappingParams& params() const { return params_; }

 private:
  explicit VolumetricMap(const MappingParams& params) : params_(params), voxels_(params.voxels), mesh_(params.mesh) {}
  Status Check(TimeUs time_us, const LaserScan& scan, const SensorInfo& sensor, const Eigen::Isometry3d& T_map_base) const;
  void AdvanceRoute(const Eigen::Isometry3d& T_map_base);
  void AddToPlanVoid(const CrossSection& section, const Eigen::Isometry3d& T_base_sensor);
  bool Moved(std::map<std::uint16_t, Eigen::Vector3d>* last, std::uint16_t id, const Eigen::Vector3d& p, double spacing_m);

  MappingParams params_;
  VoxelMap voxels_;
  SectionMeshBuilder mesh_;
  PointCloud3 cloud_;
  std::vector<CrossSection> sections_;
  PlanVoidGrid plan_void_{kPlanVoidCell_m};
  ColumnProfile last_profile_;                      // of the last kept section (empty: chain broken)
  Eigen::Vector3d last_profile_origin_ = Eigen::Vector3d::Zero();
  std::optional<std::uint16_t> section_sensor_;
  std::map<std::uint16_t, Eigen::Vector3d> last_cloud_origin_, last_ring_origin_;  // by sensor id
  std::vector<ElevationSample> elevation_;
  std::optional<Eigen::Vector3d> last_base_;
  double route_m_ = 0.0;
  double next_elevation_m_ = 0.0;
  std::vector<MapBeam> beams_;  // scratch
  VolumetricMapStats stats_;
};

}  // namespace adit::mapping
