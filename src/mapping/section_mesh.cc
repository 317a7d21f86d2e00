#include "mapping/section_mesh.h"

#include <utility>

namespace adit::mapping {

void SectionMeshBuilder::Triangle(std::int64_t a, std::int64_t b, std::int64_t c) {
  const std::vector<Eigen::Vector3d>& v = mesh_.vertices_m;
  const double edge_max = params_.edge_max_m;
  if ((v[a] - v[b]).norm() > edge_max || (v[b] - v[c]).norm() > edge_max || (v[c] - v[a]).norm() > edge_max) return;
  // Step 3: the face looks at the sensor that saw it (whichever way the beams run).
  const Eigen::Vector3d normal = (v[b] - v[a]).cross(v[c] - v[a]);
  if (normal.dot(sensor_m_ - v[a]) < 0.0) std::swap(b, c);
  mesh_.faces.push_back({static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(b), static_cast<std::uint32_t>(c)});
  ++added_;
}

// Step 2 and 3: (a, b) old ring, (c, d) new ring, -1 for a gap; cyclic order a, c, d, b.
std::int64_t SectionMeshBuilder::JoinQuad(std::int64_t a, std::int64_t b, std::int64_t c, std::int64_t d) {
  const std::int64_t before = added_;
  const int valid = (a >= 0) + (b >= 0) + (c >= 0) + (d >= 0);
  if (valid == 4) {
    const std::vector<Eigen::Vector3d>& v = mesh_.vertices_m;
    if ((v[a] - v[d]).squaredNorm() <= (v[b] - v[c]).squaredNorm()) {
      Triangle(a, c, d);
      Triangle(a, d, b);
    } else {
      Triangle(a, c, b);
      Triangle(b, c, d);
    }
  } else if (valid == 3) {
    if (a < 0) Triangle(c, d, b);
    if (b < 0) Triangle(a, c, d);
    if (c < 0) Triangle(a, d, b);
    if (d < 0) Triangle(a, c, b);
  }
  return added_ - before;
}

std::int64_t SectionMeshBuilder::Add(const CrossSection& section) {
  Ring ring{section.origin_map_m, std::vector<std::int64_t>(section.valid.size(), -1)};
  for (std::size_t i = 0; i < section.valid.size(); ++i) {
    if (!section.valid[i]) continue;
    ring.vertex[i] = static_cast<std::int64_t>(mesh_.vertices_m.size());
    mesh_.vertices_m.push_back(section.ring_map_m[i]);
  }
  std::int64_t added = 0;
  sensor_m_ = section.origin_map_m;
  auto last = last_ring_.find(section.sensor_id);
  // Step 1: join only a neighbour of the same shape, near enough.
  if (last != last_ring_.end() && last->second.vertex.size() == ring.vertex.size() &&
      (last->second.origin_m - ring.origin_m).norm() <= params_.ring_gap_max_m) {
    const std::vector<std::int64_t>& old = last->second.vertex;
    for (std::size_t b = 0; b + 1 < ring.vertex.size(); ++b) {
      added += JoinQuad(old[b], old[b + 1], ring.vertex[b], ring.vertex[b + 1]);
    }
  }
  last_ring_[section.sensor_id] = std::move(ring);
  return added;
}

}  // namespace adit::mapping
