#include "render/scene.h"

#include <cmath>
#include <cstdio>

namespace adit::render {
namespace {

bool Finite(const Eigen::Vector3f& p) { return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z()); }

std::string Describe(const Eigen::Vector3f& p) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "(%g, %g, %g)", p.x(), p.y(), p.z());
  return buffer;
}

void Grow(const Eigen::Vector3f& p, Bounds* b) {
  b->min = b->min.cwiseMin(p);
  b->max = b->max.cwiseMax(p);
}

}  // namespace

std::array<Eigen::Vector3f, 8> Bounds::Corners() const {
  std::array<Eigen::Vector3f, 8> corners;
  for (int i = 0; i < 8; ++i) {
    corners[i] = Eigen::Vector3f((i & 1) ? max.x() : min.x(), (i & 2) ? max.y() : min.y(), (i & 4) ? max.z() : min.z());
  }
  return corners;
}

Outcome<Bounds> CloudBounds(const Points3f& points, const std::string& what) {
  if (points.empty()) return Error{what + ": the cloud is empty: nothing to draw"};
  Bounds b{points[0], points[0]};
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!Finite(points[i])) return Error{what + ": point " + std::to_string(i) + " is not finite " + Describe(points[i])};
    Grow(points[i], &b);
  }
  return b;
}

Outcome<Bounds> MeshBounds(const TriangleMesh& mesh, const std::string& what) {
  if (mesh.triangles.empty()) return Error{what + ": the mesh has no faces: nothing to draw"};
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    if (!Finite(mesh.vertices[i])) {
      return Error{what + ": vertex " + std::to_string(i) + " is not finite " + Describe(mesh.vertices[i])};
    }
  }
  Bounds b;
  bool first = true;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (std::uint32_t index : mesh.triangles[t]) {
      if (index >= mesh.vertices.size()) {
        return Error{what + ": face " + std::to_string(t) + " names vertex " + std::to_string(index) + " of " +
                     std::to_string(mesh.vertices.size())};
      }
      if (first) b = Bounds{mesh.vertices[index], mesh.vertices[index]};
      first = false;
      Grow(mesh.vertices[index], &b);
    }
  }
  return b;
}

}  // namespace adit::render
