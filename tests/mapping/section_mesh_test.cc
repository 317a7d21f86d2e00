// Cross-sections and their mesh (mapping/cross_section.h, section_mesh.h): the plane test,
// the 180-degree laser's area above its chord, and holes left open -- a run of beams
// without a return and a depth jump are never bridged.
#include <catch2/catch.hpp>
#include <cmath>

#include "mapping/cross_section.h"
#include "mapping/section_mesh.h"
#include "tunnel_scans.h"

namespace adit::mapping {
namespace {

using test::kPi;

TEST_CASE("the upward mount is a cross plane; the horizontal and vertical mounts are not") {
  MountPose upward;
  upward.pitch_rad = -kPi / 2;
  CHECK(IsCrossPlane(MountIsometry(upward), 0.17));
  CHECK_FALSE(IsCrossPlane(MountIsometry(MountPose{}), 0.17));
  MountPose vertical;
  vertical.roll_rad = kPi / 2;
  CHECK_FALSE(IsCrossPlane(MountIsometry(vertical), 0.17));
  // The library's beam geometry agrees with the tests' independent one.
  const Eigen::Vector3d d = MountIsometry(upward).linear() * BeamDirection(0.3, 0.0);
  CHECK((d - Eigen::Vector3d(0.0, std::sin(0.3), std::cos(0.3))).norm() < 1e-12);
}

TEST_CASE("a 180-degree upward laser measures the area above its own level, nothing below") {
  const test::BoxTunnel box;
  const SensorInfo laser = test::UpwardLaser();
  auto range = [&](const Eigen::Vector3d& o, const Eigen::Vector3d& d) { return box.Range(o, d); };
  const Eigen::Isometry3d T = test::PoseAtX(0.0);
  const LaserScan scan = test::Scan(laser, 181, kPi, T, range);
  const CrossSection s = MakeCrossSection(0, scan, MountIsometry(laser.T_base_sensor), T, 0.0);
  CHECK(s.area_m2 == Approx(4.0 * (2.2 - 1.0)).epsilon(1e-3));
  CHECK(s.height_m == Approx(1.2).margin(1e-4));
}

TEST_CASE("mesh: a run of beams without a return stays a hole") {
  const test::BoxTunnel box;
  const SensorInfo laser = test::UpwardLaser();
  auto range = [&](const Eigen::Vector3d& o, const Eigen::Vector3d& d) { return box.Range(o, d); };
  SectionMeshBuilder mesh(SectionMeshParams{});
  const Eigen::Isometry3d T_base_sensor = MountIsometry(laser.T_base_sensor);
  std::int64_t faces = 0;
  for (int i = 0; i < 20; ++i) {
    const Eigen::Isometry3d T = test::PoseAtX(0.1 * i);
    LaserScan scan = test::Scan(laser, 271, 1.5 * kPi, T, range);
    for (int b = 130; b <= 140; ++b) scan.ranges_m[b] = 0.0f;  // no return: a patch of roof
    faces += mesh.Add(MakeCrossSection(0, scan, T_base_sensor, T, 0.0));
  }
  // 19 strips of 270 quads, less the 12 quads touching the 11 missing beams.
  CHECK(faces == 19 * 2 * (270 - 12));
  CHECK(static_cast<std::int64_t>(mesh.mesh().faces.size()) == faces);
  for (const auto& f : mesh.mesh().faces) {
    for (std::uint32_t v : f) {
      const Eigen::Vector3d& p = mesh.mesh().vertices_m[v];
      const double beam_angle_deg = std::atan2(p.y(), p.z() - 1.0) * 180.0 / kPi;  // 0 = straight up
      CHECK_FALSE((beam_angle_deg > -4.5 && beam_angle_deg < 4.5));
    }
  }
}

TEST_CASE("mesh: a depth jump is not bridged, and far sections are not joined") {
  SectionMeshParams params;
  SectionMeshBuilder mesh(params);
  auto section = [](double x, double far_from) {
    CrossSection s;
    s.origin_map_m = {x, 0, 1};
    for (int b = 0; b < 10; ++b) {
      s.ring_map_m.push_back({x, -1.0 + 0.1 * b, b >= far_from ? 5.0 : 2.0});
      s.valid.push_back(true);
    }
    return s;
  };
  mesh.Add(section(0.0, 5));
  CHECK(mesh.Add(section(0.1, 5)) == 2 * 8);  // the quad across the 3 m jump is dropped
  CHECK(mesh.Add(section(2.0, 5)) == 0);      // 1.9 m on: a dropout, not joined
  // Between rings the upper half jumps 3 m: dropped, except the one triangle of quad 4 that
  // lies wholly on the near surface.
  CHECK(mesh.Add(section(2.1, 99)) == 2 * 4 + 1);
}

}  // namespace
}  // namespace adit::mapping
