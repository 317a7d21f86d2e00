// A triangle mesh from consecutive cross-sections (mapping/cross_section.h): each kept
// section's valid returns become vertices, and the quad between beams b, b+1 of one section
// and b, b+1 of the next is split into two triangles.
//   1. A section is joined to the previous one of the same sensor only when both have the
//      same beam count and their sensors are at most ring_gap_max_m apart (a dropout or a
//      jump leaves the mesh open there).
//   2. Quad (a, b) on the old ring, (c, d) on the new ring: with all four returns valid it
//      is split along its shorter diagonal; with three valid, their one triangle; fewer,
//      nothing. A triangle with an edge longer than edge_max_m spans a hole or a depth
//      jump (a beam into a cross-cut, an occlusion) and is dropped: holes are never bridged.
//   3. Every face is wound counter-clockwise seen from the sensor that saw it (the new
//      ring's), so its normal points into the open drift whichever way the beams run.
#pragma once

#include <cstdint>
#include <map>
#include <vector>

#include "mapping/cross_section.h"
#include "mapping/mapping_params.h"
#include "mapping/mesh_types.h"

namespace adit::mapping {

class SectionMeshBuilder {
 public:
  explicit SectionMeshBuilder(const SectionMeshParams& params) : params_(params) {}

  // Adds the section's valid returns as vertices and joins it to the previous section of
  // its sensor; returns the number of triangles added.
  std::int64_t Add(const CrossSection& section);

  const TriangleMesh& mesh() const { return mesh_; }

 private:
  struct Ring {
    Eigen::Vector3d origin_m;
    std::vector<std::int64_t> vertex;  // per beam: index into the mesh, -1 for a gap
  };
  void Triangle(std::int64_t a, std::int64_t b, std::int64_t c);
  std::int64_t JoinQuad(std::int64_t a, std::int64_t b, std::int64_t c, std::int64_t d);

  SectionMeshParams params_;
  TriangleMesh mesh_;
  std::map<std::uint16_t, Ring> last_ring_;  // by sensor id
  std::int64_t added_ = 0;
  Eigen::Vector3d sensor_m_ = Eigen::Vector3d::Zero();  // of the section being joined
};

}  // namespace adit::mapping
