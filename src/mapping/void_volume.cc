#include "mapping/void_volume.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <utility>

#include "io/json_writer.h"

namespace adit::mapping {
namespace {

void Cell(double value, std::string* out, bool last = false) {
  AppendJsonNumber(value, out);
  *out += last ? '\n' : ',';
}

struct CellMark {
  std::int64_t slab = 0;                            // index of the last slab integrated here
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();  // its unit direction of travel
};
using CellMap = std::map<std::pair<std::int64_t, std::int64_t>, CellMark>;

// Step 2: the cell or one of its 8 neighbours (so a pass whose centroid falls just over a
// cell border is still found) was integrated long ago, or by a slab going the other way
// (the vehicle turned round and drives back out).
bool Revisited(const CellMap& cells, const std::pair<std::int64_t, std::int64_t>& cell, std::int64_t index,
               const Eigen::Vector3d& direction, std::int64_t recent) {
  for (std::int64_t dx = -1; dx <= 1; ++dx) {
    for (std::int64_t dy = -1; dy <= 1; ++dy) {
      auto it = cells.find({cell.first + dx, cell.second + dy});
      if (it == cells.end()) continue;
      if (index - it->second.slab > recent || it->second.direction.dot(direction) < 0.0) return true;
    }
  }
  return false;
}

}  // namespace

VoidVolume ComputeVoidVolume(const std::vector<CrossSection>& sections, const SectionMeshParams& mesh,
                             const ProductParams& products) {
  VoidVolume v;
  CellMap cells;  // plan cell -> the last slab integrated in it
  const CrossSection* prev = nullptr;
  std::int64_t index = 0;
  for (const CrossSection& s : sections) {
    if (s.area_m2 <= 0.0) {
      prev = nullptr;  // a section without an area breaks the chain: nothing to integrate
      continue;
    }
    if (prev != nullptr) {
      const double length_m = (s.centroid_map_m - prev->centroid_map_m).norm();
      const Eigen::Vector3d mid = 0.5 * (s.centroid_map_m + prev->centroid_map_m);
      const std::pair<std::int64_t, std::int64_t> cell{static_cast<std::int64_t>(std::floor(mid.x() / products.revisit_cell_m)),
                                                       static_cast<std::int64_t>(std::floor(mid.y() / products.revisit_cell_m))};
      ++index;
      if ((s.origin_map_m - prev->origin_map_m).norm() > mesh.ring_gap_max_m) {  // step 1
        v.gap_m += length_m;
      } else if (const Eigen::Vector3d direction = (s.centroid_map_m - prev->centroid_map_m) / std::max(length_m, 1e-12);
                 Revisited(cells, cell, index, direction, products.revisit_sections)) {
        v.revisit_m += length_m;  // step 2
      } else {
        v.volume_m3 += 0.5 * (prev->area_m2 + s.area_m2) * length_m;
        v.integrated_m += length_m;
        ++v.slabs;
        cells[cell] = CellMark{index, (s.centroid_map_m - prev->centroid_map_m) / std::max(length_m, 1e-12)};
      }
    }
    prev = &s;
  }
  return v;
}

std::vector<SectionProfile> SectionProfiles(const std::vector<CrossSection>& sections, double step_m) {
  std::vector<SectionProfile> out;
  std::int64_t station = -1;         // index k of the station k * step_m being filled
  double best_error_m = 0.0;
  for (const CrossSection& s : sections) {
    if (s.area_m2 <= 0.0) continue;
    const std::int64_t k = static_cast<std::int64_t>(std::llround(s.route_m / step_m));
    const double error_m = std::abs(s.route_m - static_cast<double>(k) * step_m);
    if (error_m > 0.5 * step_m) continue;
    const SectionProfile row{s.route_m, s.width_m, s.height_m, s.area_m2, s.centroid_map_m};
    if (k != station) {
      out.push_back(row);
      station = k;
      best_error_m = error_m;
    } else if (error_m < best_error_m) {
      out.back() = row;
      best_error_m = error_m;
    }
  }
  return out;
}

std::string SectionsCsv(const std::vector<SectionProfile>& profiles) {
  std::string out = "distance_m,width_m,height_m,area_m2,x_m,y_m,z_m\n";
  for (const SectionProfile& p : profiles) {
    Cell(p.distance_m, &out);
    Cell(p.width_m, &out);
    Cell(p.height_m, &out);
    Cell(p.area_m2, &out);
    Cell(p.centroid_m.x(), &out);
    Cell(p.centroid_m.y(), &out);
    Cell(p.centroid_m.z(), &out, true);
  }
  return out;
}

std::string ElevationCsv(const std::vector<ElevationSample>& samples) {
  std::string out = "distance_m,x_m,y_m,z_m,grade_pct\n";
  for (const ElevationSample& s : samples) {
    Cell(s.distance_m, &out);
    Cell(s.position_m.x(), &out);
    Cell(s.position_m.y(), &out);
    Cell(s.position_m.z(), &out);
    Cell(s.grade_pct, &out, true);
  }
  return out;
}

}  // namespace adit::mapping
