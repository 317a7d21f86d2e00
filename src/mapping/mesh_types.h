// The geometric products of the volumetric map: a point cloud and a triangle mesh, both in
// the map frame, as PLY writes them (mapping/ply.h).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

namespace adit::mapping {

struct PointCloud3 {
  std::vector<Eigen::Vector3d> points_m;
};

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices_m;
  // Counter-clockwise seen from the sensor that measured them: normals point into the drift.
  std::vector<std::array<std::uint32_t, 3>> faces;
};

}  // namespace adit::mapping
