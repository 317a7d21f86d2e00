// What the 3-D views draw: a point cloud or a triangle mesh as plain vectors, so render/
// depends on no map type (src/mapping's voxel map and mesh convert with a few lines), and
// the checks that turn bad input into a clear error before anything reaches OpenGL.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "base/error.h"

namespace adit::render {

using Points3f = std::vector<Eigen::Vector3f>;

struct TriangleMesh {
  Points3f vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;  // indices into vertices
};

// Axis-aligned box of a model.
struct Bounds {
  Eigen::Vector3f min = Eigen::Vector3f::Zero();
  Eigen::Vector3f max = Eigen::Vector3f::Zero();

  Eigen::Vector3f Center() const { return 0.5f * (min + max); }
  Eigen::Vector3f Extent() const { return max - min; }
  std::array<Eigen::Vector3f, 8> Corners() const;
};

// The box of a cloud, or an error: "WHAT: the cloud is empty", "WHAT: point 12 is not
// finite (nan, 0, 1)".
Outcome<Bounds> CloudBounds(const Points3f& points, const std::string& what);

// The box of the vertices the triangles use, or an error: no faces, an index out of range,
// a non-finite vertex.
Outcome<Bounds> MeshBounds(const TriangleMesh& mesh, const std::string& what);

}  // namespace adit::render
