#include "mapping/plan_void.h"

#include <algorithm>
#include <cmath>

namespace adit::mapping {
namespace {

// Floor division of a cell index into its tile and the cell within it.
std::int64_t FloorDiv(std::int64_t a, std::int64_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

float HeightAt(const ColumnProfile& p, std::int64_t k) {
  const std::int64_t i = k - p.k_min;
  if (i < 0 || i >= static_cast<std::int64_t>(p.height_m.size())) return 0.0f;
  return p.height_m[static_cast<std::size_t>(i)];
}

}  // namespace

ColumnProfile MakeColumnProfile(const std::vector<Eigen::Vector2d>& ring_base_yz, double sensor_x_m,
                                const Eigen::Isometry3d& T_map_base, double spacing_m) {
  ColumnProfile p;
  p.spacing_m = spacing_m;
  const Eigen::Matrix3d& R = T_map_base.linear();
  const double cos_tilt = R(2, 2);  // base z axis' vertical component
  if (ring_base_yz.size() < 3 || !(cos_tilt > 0.5) || !(spacing_m > 0.0)) return p;
  const Eigen::Vector2d lateral = R.col(1).head<2>();
  if (lateral.norm() < 1e-9) return p;
  p.lateral_plan = lateral.normalized();
  p.forward_plan = Eigen::Vector2d(p.lateral_plan.y(), -p.lateral_plan.x());
  double z_lo = ring_base_yz[0].y(), z_hi = z_lo;
  for (const Eigen::Vector2d& q : ring_base_yz) z_lo = std::min(z_lo, q.y()), z_hi = std::max(z_hi, q.y());
  p.origin_plan_m = (T_map_base * Eigen::Vector3d(sensor_x_m, 0.0, 0.5 * (z_lo + z_hi))).head<2>();

  // Even-odd rule: every edge of the closed ring adds its z at each sample it spans; an
  // edge spans samples k with y_k in [min y, max y), so a vertex is counted once.
  std::vector<std::pair<std::int64_t, double>> crossings;
  const std::size_t n = ring_base_yz.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = ring_base_yz[i];
    const Eigen::Vector2d& b = ring_base_yz[(i + 1) % n];
    if (a.x() == b.x()) continue;
    const double y0 = std::min(a.x(), b.x()), y1 = std::max(a.x(), b.x());
    const std::int64_t k0 = static_cast<std::int64_t>(std::ceil(y0 / spacing_m));
    const std::int64_t k1 = static_cast<std::int64_t>(std::ceil(y1 / spacing_m));
    for (std::int64_t k = k0; k < k1; ++k) {
      const double y = static_cast<double>(k) * spacing_m;
      const double t = (y - a.x()) / (b.x() - a.x());
      crossings.emplace_back(k, a.y() + t * (b.y() - a.y()));
    }
  }
  if (crossings.empty()) return p;
  std::sort(crossings.begin(), crossings.end());
  p.k_min = crossings.front().first;
  p.height_m.assign(static_cast<std::size_t>(crossings.back().first - p.k_min + 1), 0.0f);
  for (std::size_t i = 0; i < crossings.size();) {
    std::size_t j = i;
    while (j < crossings.size() && crossings[j].first == crossings[i].first) ++j;
    double inside_m = 0.0;
    for (std::size_t q = i; q + 1 < j; q += 2) inside_m += crossings[q + 1].second - crossings[q].second;
    p.height_m[static_cast<std::size_t>(crossings[i].first - p.k_min)] = static_cast<float>(inside_m / cos_tilt);
    i = j;
  }
  return p;
}

void PlanVoidGrid::Raise(std::int64_t ix, std::int64_t iy, float height_m) {
  const std::pair<std::int64_t, std::int64_t> key{FloorDiv(ix, kTileEdge), FloorDiv(iy, kTileEdge)};
  auto it = tiles_.find(key);
  if (it == tiles_.end()) {
    Tile t;
    t.fill(-1.0f);
    it = tiles_.emplace(key, t).first;
  }
  float& cell = it->second[static_cast<std::size_t>((iy - key.second * kTileEdge) * kTileEdge + (ix - key.first * kTileEdge))];
  cell = std::max(cell, height_m);
}

void PlanVoidGrid::AddSlab(const ColumnProfile& a, const ColumnProfile& b) {
  if (a.empty() || b.empty() || a.forward_plan.dot(b.forward_plan) <= 0.0) return;
  const double s = a.spacing_m;
  const std::int64_t k_lo = std::min(a.k_min, b.k_min);
  const std::int64_t k_hi = std::max(a.k_min + static_cast<std::int64_t>(a.height_m.size()),
                                     b.k_min + static_cast<std::int64_t>(b.height_m.size()));
  for (std::int64_t k = k_lo - 1; k < k_hi; ++k) {  // the quad between samples k and k + 1
    const float ha0 = HeightAt(a, k), ha1 = HeightAt(a, k + 1), hb0 = HeightAt(b, k), hb1 = HeightAt(b, k + 1);
    if (ha0 <= 0.0f && ha1 <= 0.0f && hb0 <= 0.0f && hb1 <= 0.0f) continue;
    const double y0 = static_cast<double>(k) * s, y1 = y0 + s;
    const Eigen::Vector2d corners[4] = {a.origin_plan_m + y0 * a.lateral_plan, a.origin_plan_m + y1 * a.lateral_plan,
                                        b.origin_plan_m + y0 * b.lateral_plan, b.origin_plan_m + y1 * b.lateral_plan};
    Eigen::Vector2d lo = corners[0], hi = corners[0];
    for (const Eigen::Vector2d& c : corners) lo = lo.cwiseMin(c), hi = hi.cwiseMax(c);
    const std::int64_t ix0 = static_cast<std::int64_t>(std::floor(lo.x() / cell_m_ - 0.5));
    const std::int64_t ix1 = static_cast<std::int64_t>(std::ceil(hi.x() / cell_m_ - 0.5));
    const std::int64_t iy0 = static_cast<std::int64_t>(std::floor(lo.y() / cell_m_ - 0.5));
    const std::int64_t iy1 = static_cast<std::int64_t>(std::ceil(hi.y() / cell_m_ - 0.5));
    for (std::int64_t iy = iy0; iy <= iy1; ++iy) {
      for (std::int64_t ix = ix0; ix <= ix1; ++ix) {
        const Eigen::Vector2d c((static_cast<double>(ix) + 0.5) * cell_m_, (static_cast<double>(iy) + 0.5) * cell_m_);
        const double da = (c - a.origin_plan_m).dot(a.forward_plan);
        const double db = (c - b.origin_plan_m).dot(b.forward_plan);
        if (!(da >= 0.0 && db < 0.0)) continue;
        const double t = da / (da - db);
        const double u = ((1.0 - t) * (c - a.origin_plan_m).dot(a.lateral_plan) +
                          t * (c - b.origin_plan_m).dot(b.lateral_plan)) / s;
        const double f = u - static_cast<double>(k);
        if (!(f >= 0.0 && f < 1.0)) continue;
        const double h = (1.0 - t) * ((1.0 - f) * ha0 + f * ha1) + t * ((1.0 - f) * hb0 + f * hb1);
        Raise(ix, iy, static_cast<float>(h));
      }
    }
  }
}

double PlanVoidGrid::Volume_m3() const {
  double sum = 0.0;
  for (const auto& [key, tile] : tiles_) {
    for (const float h : tile) sum += h > 0.0f ? static_cast<double>(h) : 0.0;
  }
  return sum * cell_m_ * cell_m_;
}

double PlanVoidGrid::Area_m2() const {
  std::int64_t n = 0;
  for (const auto& [key, tile] : tiles_) {
    for (const float h : tile) n += h >= 0.0f ? 1 : 0;
  }
  return static_cast<double>(n) * cell_m_ * cell_m_;
}

}  // namespace adit::mapping
