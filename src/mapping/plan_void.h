// The void volume as a plan (2.5-D) grid of column heights swept by the cross-sections, so
// that space seen twice counts once (docs/mapping.md, "Void volume").
//
// Why: summing slabs (A_i + A_{i+1}) / 2 * |c_{i+1} - c_i| (mapping/void_volume.h) is exact
// in a single drift, but at a junction a section that looks down the cross-cut sweeps the
// cross-cut's volume once while driving past, and again while driving along it later; a room
// or a loop is counted once per pass (Bruceton: 12 525 m^3 summed). A plan grid takes the
// union instead of the sum:
//   1. Each section becomes a column profile (MakeColumnProfile): at lateral samples every
//      `spacing_m` along the plane's plan trace (base +y), the length of the vertical line
//      through the section's polygon (ring closed by its chord, as mapping/cross_section.h),
//      by the even-odd rule, divided by the base z axis' vertical component (on a uniform
//      grade the section plane is normal to the floor: its extent is H cos(grade), the
//      column's vertical height H).
//   2. Two consecutive joined sections bound a slab: a plan cell whose centre lies between
//      the two planes' traces (d_a >= 0 > d_b along their forward normals) takes the height
//      interpolated linearly between the two profiles at its lateral position, and the cell
//      keeps the LARGEST height any slab gave it (max, not sum: overlap counts once).
//   3. The volume is the sum of cell heights times the cell area, in key order.
// Unobserved space is never filled: a cell no slab covered holds nothing (not zero void, not
// rock: absent), and within a section only the polygon's own chords close it. The grid is
// 2.5-D: a drift passing over another would be merged into one column (none in the worlds
// measured). Pure and integer-keyed: the same sections give the same bytes.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

namespace adit::mapping {

struct ColumnProfile {
  Eigen::Vector2d origin_plan_m = Eigen::Vector2d::Zero();  // plan point of lateral 0 (the sensor)
  Eigen::Vector2d lateral_plan = Eigen::Vector2d::UnitY();  // unit plan direction of base +y
  Eigen::Vector2d forward_plan = Eigen::Vector2d::UnitX();  // unit plan normal of the trace (towards base +x)
  double spacing_m = 0.05;
  std::int64_t k_min = 0;          // height_m[i] is at lateral (k_min + i) * spacing_m
  std::vector<float> height_m;     // vertical void height, >= 0
  bool empty() const { return height_m.empty(); }
};

// Step 1. ring_base_yz: the section's valid returns in beam order, in the base y-z plane;
// sensor_x_m: the plane's base x; T_map_base: the vehicle. Fewer than 3 returns, or a base
// z axis within 60 degrees of horizontal: an empty profile.
ColumnProfile MakeColumnProfile(const std::vector<Eigen::Vector2d>& ring_base_yz, double sensor_x_m,
                                const Eigen::Isometry3d& T_map_base, double spacing_m);

class PlanVoidGrid {
 public:
  explicit PlanVoidGrid(double cell_m) : cell_m_(cell_m) {}

  // Step 2 for the slab between consecutive sections a and b (a first). Nothing when either
  // is empty or their planes face opposite ways (the vehicle turned round between them).
  void AddSlab(const ColumnProfile& a, const ColumnProfile& b);

  double Volume_m3() const;  // step 3
  double Area_m2() const;    // plan area of the covered cells
  double cell_m() const { return cell_m_; }

 private:
  static constexpr int kTileBits = 5;  // 32 x 32 cells per tile
  static constexpr int kTileEdge = 1 << kTileBits;
  using Tile = std::array<float, kTileEdge * kTileEdge>;  // -1: not covered
  void Raise(std::int64_t ix, std::int64_t iy, float height_m);

  double cell_m_;
  std::map<std::pair<std::int64_t, std::int64_t>, Tile> tiles_;  // ordered: sums in key order
};

}  // namespace adit::mapping
