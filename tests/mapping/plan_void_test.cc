// The plan void grid (mapping/plan_void.h): column profiles of a section polygon, slabs
// between sections, and the union that makes overlapping slabs (a junction looked into and
// then driven, a drift driven twice) count once where the section sum counts them twice.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "mapping/plan_void.h"

namespace adit::mapping {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A rectangle y in [y0, y1], z in [0, h] in the base y-z plane, in ring (beam) order.
std::vector<Eigen::Vector2d> Box(double y0, double y1, double h) {
  return {{y1, 0.0}, {y1, h}, {y0, h}, {y0, 0.0}};
}

Eigen::Isometry3d Pose(double x, double y, double yaw, double pitch = 0.0, double z = 0.0) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

// Sections every `step` from (x0, y0) along `yaw` for `length`, each a box in its own frame.
void Sweep(PlanVoidGrid* grid, double x0, double y0, double yaw, double length, double step,
           const std::vector<Eigen::Vector2d>& ring) {
  ColumnProfile last;
  const int n = static_cast<int>(std::llround(length / step));
  for (int i = 0; i <= n; ++i) {
    const double s = i * step;
    ColumnProfile p = MakeColumnProfile(ring, 0.0, Pose(x0 + s * std::cos(yaw), y0 + s * std::sin(yaw), yaw), 0.05);
    if (!last.empty()) grid->AddSlab(last, p);
    last = p;
  }
}

TEST_CASE("plan void: the column profile of a box is its height across its width") {
  const ColumnProfile p = MakeColumnProfile(Box(-1.97, 2.03, 2.2), 0.0, Pose(0, 0, 0), 0.05);
  REQUIRE_FALSE(p.empty());
  double area = 0.0;
  for (const float h : p.height_m) {
    CHECK((h == Approx(2.2).margin(1e-6) || h == 0.0f));
    area += h * 0.05;
  }
  CHECK(area == Approx(4.0 * 2.2).margin(0.05 * 2.2));
  // A polygon with a notch: the even-odd rule counts the two parts, not the gap between.
  const std::vector<Eigen::Vector2d> u = {{1, 0}, {1, 2}, {0.5, 2}, {0.5, 1}, {-0.5, 1}, {-0.5, 2}, {-1, 2}, {-1, 0}};
  const ColumnProfile q = MakeColumnProfile(u, 0.0, Pose(0, 0, 0), 0.05);
  REQUIRE(q.k_min <= 0);
  CHECK(q.height_m[static_cast<std::size_t>(0 - q.k_min)] == Approx(1.0).margin(1e-6));     // under the notch
  CHECK(q.height_m[static_cast<std::size_t>(15 - q.k_min)] == Approx(2.0).margin(1e-6));    // y = 0.75
  CHECK(MakeColumnProfile({{0, 0}, {1, 1}}, 0.0, Pose(0, 0, 0), 0.05).empty());              // < 3 returns
}

TEST_CASE("plan void: a straight sweep is width x height x length") {
  PlanVoidGrid grid(0.05);
  Sweep(&grid, 0.013, 0.0, 0.0, 20.0, 0.1, Box(-2.0, 2.0, 2.2));
  CHECK(grid.Volume_m3() == Approx(4.0 * 2.2 * 20.0).epsilon(0.005));
  // Covered cells: the width, plus the cells whose centres fall in the one-sample taper
  // between the last sample inside and the first outside (5 cm here).
  CHECK(grid.Area_m2() >= 4.0 * 20.0);
  CHECK(grid.Area_m2() <= (4.0 + 0.05 + 0.05) * 20.0);
}

TEST_CASE("plan void: on a grade the column is the vertical height, not the section's") {
  // Sections normal to a 5 % floor: the section's extent is H cos(pitch), the column H.
  const double pitch = -std::atan(0.05), H = 2.2;
  PlanVoidGrid grid(0.05);
  ColumnProfile last;
  for (int i = 0; i <= 200; ++i) {
    const double x = 0.1 * i;
    ColumnProfile p = MakeColumnProfile(Box(-2.0, 2.0, H * std::cos(pitch)), 0.0, Pose(x, 0, 0, pitch, 0.05 * x), 0.05);
    if (!last.empty()) grid.AddSlab(last, p);
    last = p;
  }
  CHECK(grid.Volume_m3() == Approx(4.0 * H * 20.0).epsilon(0.005));
}

TEST_CASE("plan void: a drift swept twice, or a cross-cut looked into then driven, counts once") {
  PlanVoidGrid once(0.05), twice(0.05);
  Sweep(&once, 0.0, 0.0, 0.0, 20.0, 0.1, Box(-1.99, 2.01, 2.2));
  Sweep(&twice, 0.0, 0.0, 0.0, 20.0, 0.1, Box(-1.99, 2.01, 2.2));
  Sweep(&twice, 20.0, 0.0, kPi, 20.0, 0.1, Box(-2.01, 1.99, 2.2));  // back the other way: the same walls
  // The second pass adds at most the difference of its edge tapers (its samples fall
  // elsewhere across the walls): a few tenths of a percent, never a second copy.
  CHECK(twice.Volume_m3() == Approx(once.Volume_m3()).epsilon(0.005));
  CHECK(twice.Volume_m3() >= once.Volume_m3());

  // A T: the main drift x in [0, 20], |y| < 2; a cross-cut x in [8, 12], y in [2, 22]. Driving
  // past, sections in x in [8, 12] see 20 m up the cross-cut; then the vehicle drives up it.
  PlanVoidGrid tee(0.05);
  ColumnProfile last;
  for (int i = 0; i <= 200; ++i) {
    const double x = 0.1 * i;
    const bool open = x > 8.0 && x < 12.0;
    ColumnProfile p = MakeColumnProfile(Box(-2.0, open ? 22.0 : 2.0, 2.2), 0.0, Pose(x, 0, 0), 0.05);
    if (!last.empty()) tee.AddSlab(last, p);
    last = p;
  }
  const double passed = tee.Volume_m3();
  Sweep(&tee, 10.0, 2.0, 0.5 * kPi, 20.0, 0.1, Box(-2.0, 2.0, 2.2));  // up the cross-cut
  const double truth = 2.2 * (4.0 * 20.0 + 4.0 * 20.0);
  CHECK(passed == Approx(truth).epsilon(0.02));          // seen from the drift: already nearly all of it
  CHECK(tee.Volume_m3() == Approx(truth).epsilon(0.01));  // driving it adds the edges, not a second copy
}

TEST_CASE("plan void: opposite planes or an empty profile add nothing; the same input gives the same sum") {
  PlanVoidGrid grid(0.05);
  const ColumnProfile a = MakeColumnProfile(Box(-2, 2, 2.2), 0.0, Pose(0, 0, 0), 0.05);
  const ColumnProfile b = MakeColumnProfile(Box(-2, 2, 2.2), 0.0, Pose(0.1, 0, kPi), 0.05);
  grid.AddSlab(a, b);
  grid.AddSlab(a, ColumnProfile{});
  CHECK(grid.Volume_m3() == 0.0);
  PlanVoidGrid g1(0.05), g2(0.05);
  Sweep(&g1, 0.3, -0.2, 0.4, 15.0, 0.1, Box(-2.1, 1.9, 2.3));
  Sweep(&g2, 0.3, -0.2, 0.4, 15.0, 0.1, Box(-2.1, 1.9, 2.3));
  CHECK(g1.Volume_m3() == g2.Volume_m3());
  CHECK(g1.Volume_m3() == Approx(4.0 * 2.3 * 15.0).epsilon(0.005));
}

}  // namespace
}  // namespace adit::mapping
