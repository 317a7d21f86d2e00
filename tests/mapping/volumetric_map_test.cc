// VolumetricMap end to end on the analytic box and cylinder tunnels (tunnel_scans.h): the
// mesh lies on the true surface, the void volume is the tunnel's, the products are the same
// bytes twice, and bad scans are refused with a message while the map stays unchanged.
#include <catch2/catch.hpp>
#include <cmath>

#include "mapping/ply.h"
#include "mapping/products.h"
#include "mapping/volumetric_map.h"
#include "tunnel_scans.h"

namespace adit::mapping {
namespace {

using test::BoxTunnel;
using test::CylinderTunnel;
using test::kPi;

constexpr std::int64_t kBeams = 271;
constexpr double kFov = 1.5 * kPi;  // 270 degrees

template <class Tunnel>
VolumetricMap Drive(const Tunnel& tunnel, double x0_m, double x1_m, double step_m) {
  Outcome<VolumetricMap> map = VolumetricMap::Create(MappingParams{});
  REQUIRE(map.ok());
  const SensorInfo laser = test::UpwardLaser();
  auto range = [&](const Eigen::Vector3d& o, const Eigen::Vector3d& d) { return tunnel.Range(o, d); };
  const std::int64_t n = static_cast<std::int64_t>(std::llround((x1_m - x0_m) / step_m));
  for (std::int64_t i = 0; i <= n; ++i) {
    const Eigen::Isometry3d T = test::PoseAtX(x0_m + static_cast<double>(i) * step_m);
    REQUIRE_FALSE(map.value().AddScan(i * 13333, test::Scan(laser, kBeams, kFov, T, range), 0.0, laser, T));
  }
  return std::move(map.value());
}

double FirstToLastCentroid(const VolumetricMap& map) {
  return (map.sections().back().centroid_map_m - map.sections().front().centroid_map_m).norm();
}

TEST_CASE("box tunnel: void volume is width x height x length, mesh on the walls") {
  const BoxTunnel box;
  const VolumetricMap map = Drive(box, 0.0, 20.0, 0.02);
  const MapProducts p = MakeProducts(map, "test");
  const double expected = box.width_m * box.height_m * FirstToLastCentroid(map);
  CHECK(p.volume.volume_m3 == Approx(expected).epsilon(0.002));
  CHECK(p.volume.volume_m3 == Approx(4.0 * 2.2 * 20.0).epsilon(0.01));
  // The plan grid (the reported void_volume_m3) agrees with the section sum in one drift.
  CHECK(p.void_volume_m3 == Approx(expected).epsilon(0.005));
  CHECK(p.void_area_m2 >= box.width_m * (FirstToLastCentroid(map) - 0.05));  // 5 cm cells at the ends; plus the edge tapers
  CHECK(p.void_area_m2 <= (box.width_m + 0.1) * (FirstToLastCentroid(map) + 0.1));
  REQUIRE(map.mesh().faces.size() > 1000);
  double worst_vertex = 0.0, worst_face = 0.0;
  for (const Eigen::Vector3d& v : map.mesh().vertices_m) worst_vertex = std::max(worst_vertex, box.Distance(v));
  for (const auto& f : map.mesh().faces) {
    const Eigen::Vector3d c = (map.mesh().vertices_m[f[0]] + map.mesh().vertices_m[f[1]] + map.mesh().vertices_m[f[2]]) / 3.0;
    worst_face = std::max(worst_face, box.Distance(c));
  }
  CHECK(worst_vertex < 1e-5);  // float ranges
  CHECK(worst_face < 0.03);    // chords across the roof corners: 1 degree at ~2.3 m
  const CrossSection& s = map.sections()[map.sections().size() / 2];
  CHECK(s.width_m == Approx(box.width_m).margin(1e-4));
  CHECK(s.height_m == Approx(box.height_m).margin(1e-4));
  CHECK(s.area_m2 == Approx(box.width_m * box.height_m).epsilon(1e-3));
}

TEST_CASE("box tunnel: faces face into the drift") {
  const VolumetricMap map = Drive(BoxTunnel{}, 0.0, 5.0, 0.05);
  std::int64_t inward = 0;
  for (const auto& f : map.mesh().faces) {
    const Eigen::Vector3d& a = map.mesh().vertices_m[f[0]];
    const Eigen::Vector3d n = (map.mesh().vertices_m[f[1]] - a).cross(map.mesh().vertices_m[f[2]] - a);
    const Eigen::Vector3d to_axis = Eigen::Vector3d(a.x(), 0.0, 1.1) - a;
    inward += n.dot(to_axis) > 0 ? 1 : 0;
  }
  CHECK(inward == static_cast<std::int64_t>(map.mesh().faces.size()));
}

TEST_CASE("cylinder tunnel: area is the disc less the segment the 270-degree laser misses") {
  const CylinderTunnel cyl;  // sensor on the axis: every range is R
  const VolumetricMap map = Drive(cyl, 0.0, 10.0, 0.05);
  const double R = cyl.radius_m;
  const double missed_angle = 2 * kPi - kFov;
  const double area = kPi * R * R - 0.5 * R * R * (missed_angle - std::sin(missed_angle));
  // Inscribed 1-degree polygon: short of the arc by ~(1 deg)^2 / 6.
  CHECK(map.sections()[10].area_m2 == Approx(area).epsilon(2e-4));
  const MapProducts p = MakeProducts(map, "test");
  CHECK(p.volume.volume_m3 == Approx(area * FirstToLastCentroid(map)).epsilon(1e-3));
  double sum2 = 0.0;
  for (const Eigen::Vector3d& v : map.mesh().vertices_m) sum2 += cyl.Distance(v) * cyl.Distance(v);
  CHECK(std::sqrt(sum2 / static_cast<double>(map.mesh().vertices_m.size())) < 1e-5);
}

TEST_CASE("products are the same bytes on every run") {
  const MapProducts a = MakeProducts(Drive(BoxTunnel{}, 0.0, 6.0, 0.03), "test");
  const MapProducts b = MakeProducts(Drive(BoxTunnel{}, 0.0, 6.0, 0.03), "test");
  REQUIRE(a.mesh_ply);
  REQUIRE(a.cloud_ply);
  CHECK(*a.mesh_ply == *b.mesh_ply);
  CHECK(*a.cloud_ply == *b.cloud_ply);
  CHECK(a.sections_csv == b.sections_csv);
  CHECK(a.elevation_csv == b.elevation_csv);
  CHECK(a.summary_json == b.summary_json);
  Outcome<TriangleMesh> back = ParsePly(*a.mesh_ply, "mesh.ply");
  REQUIRE(back.ok());
  Outcome<std::string> again = MeshPlyBytes(back.value());
  REQUIRE(again.ok());
  CHECK(again.value() == *a.mesh_ply);
}

TEST_CASE("a drift driven out and back counts its volume once") {
  Outcome<VolumetricMap> made = VolumetricMap::Create(MappingParams{});
  REQUIRE(made.ok());
  VolumetricMap& map = made.value();
  const BoxTunnel box;
  const SensorInfo laser = test::UpwardLaser();
  auto range = [&](const Eigen::Vector3d& o, const Eigen::Vector3d& d) { return box.Range(o, d); };
  std::int64_t t = 0;
  for (int i = 0; i <= 500; ++i) {  // out 0 -> 20 m, facing +x
    const Eigen::Isometry3d T = test::PoseAtX(0.04 * i);
    REQUIRE_FALSE(map.AddScan(t += 13333, test::Scan(laser, kBeams, kFov, T, range), 0.0, laser, T));
  }
  for (int i = 500; i >= 0; --i) {  // back, facing -x
    const Eigen::Isometry3d T = test::PoseAtX(0.04 * i, kPi);
    REQUIRE_FALSE(map.AddScan(t += 13333, test::Scan(laser, kBeams, kFov, T, range), 0.0, laser, T));
  }
  const MapProducts p = MakeProducts(map, "test");
  CHECK(p.volume.volume_m3 == Approx(4.0 * 2.2 * 20.0).epsilon(0.02));
  CHECK(p.volume.revisit_m > 18.0);
  // The plan grid counts the second pass once without any revisit rule: the union.
  CHECK(p.void_volume_m3 == Approx(4.0 * 2.2 * 20.0).epsilon(0.01));
}

TEST_CASE("a dropout leaves a gap: not integrated, not meshed") {
  Outcome<VolumetricMap> made = VolumetricMap::Create(MappingParams{});
  REQUIRE(made.ok());
  VolumetricMap& map = made.value();
  const BoxTunnel box;
  const SensorInfo laser = test::UpwardLaser();
  auto range = [&](const Eigen::Vector3d& o, const Eigen::Vector3d& d) { return box.Range(o, d); };
  for (int i = 0; i <= 500; ++i) {
    const double x = 0.04 * i;
    if (x > 8.0 && x < 11.0) continue;  // 3 m without scans
    const Eigen::Isometry3d T = test::PoseAtX(x);
    REQUIRE_FALSE(map.AddScan(i * 13333, test::Scan(laser, kBeams, kFov, T, range), 0.0, laser, T));
  }
  const MapProducts p = MakeProducts(map, "test");
  CHECK(p.volume.gap_m == Approx(3.04).margin(0.05));
  CHECK(p.volume.volume_m3 == Approx(4.0 * 2.2 * (20.0 - 3.04)).epsilon(0.01));
  CHECK(p.void_volume_m3 == Approx(4.0 * 2.2 * (20.0 - 3.04)).epsilon(0.01));  // the gap is not filled
  for (const auto& f : map.mesh().faces) {
    const double x = map.mesh().vertices_m[f[0]].x();
    CHECK_FALSE((x > 8.5 && x < 10.5));
  }
}

TEST_CASE("bad scans are refused by name and leave the map unchanged") {
  Outcome<VolumetricMap> made = VolumetricMap::Create(MappingParams{});
  REQUIRE(made.ok());
  VolumetricMap& map = made.value();
  const SensorInfo laser = test::UpwardLaser();
  const BoxTunnel box;
  auto range = [&](const Eigen::Vector3d& o, const Eigen::Vector3d& d) { return box.Range(o, d); };
  const Eigen::Isometry3d T = test::PoseAtX(0.0);
  LaserScan nan_scan = test::Scan(laser, kBeams, kFov, T, range);
  nan_scan.ranges_m[7] = std::nanf("");
  Status s = map.AddScan(5, nan_scan, 0.0, laser, T);
  REQUIRE(s);
  CHECK_THAT(s->message, Catch::Contains("beam 7"));
  CHECK_THAT(s->message, Catch::Contains("'upward'"));
  LaserScan empty;
  CHECK(map.AddScan(5, empty, 0.0, laser, T));
  Eigen::Isometry3d bad_pose = T;
  bad_pose.translation().x() = std::nan("");
  s = map.AddScan(5, test::Scan(laser, kBeams, kFov, T, range), 0.0, laser, bad_pose);
  REQUIRE(s);
  CHECK_THAT(s->message, Catch::Contains("pose is not finite"));
  SensorInfo horizontal = laser;
  horizontal.kind = SensorKind::kLaserHorizontal;
  CHECK(map.AddScan(5, test::Scan(laser, kBeams, kFov, T, range), 0.0, horizontal, T));
  CHECK(map.stats().scans == 0);
  CHECK(map.voxels().blocks() == 0);
  const MapProducts p = MakeProducts(map, "test");
  CHECK_FALSE(p.cloud_ply);
  CHECK_FALSE(p.mesh_ply);
  REQUIRE(p.missing.size() == 2);
  CHECK_THAT(p.missing[0], Catch::Contains("empty"));
  CHECK_THAT(p.missing[1], Catch::Contains("no vertices"));
}

TEST_CASE("a standing vehicle gives a cloud but a mesh with no faces: an error, not a file") {
  const VolumetricMap map = Drive(BoxTunnel{}, 3.0, 3.0, 1.0);
  const MapProducts p = MakeProducts(map, "test");
  CHECK(p.cloud_ply);
  CHECK_FALSE(p.mesh_ply);
  REQUIRE(p.missing.size() == 1);
  CHECK_THAT(p.missing[0], Catch::Contains("no faces"));
}

TEST_CASE("parameters are checked by name") {
  MappingParams params;
  params.voxels.voxel_m = 0.0;
  Outcome<VolumetricMap> map = VolumetricMap::Create(params);
  REQUIRE_FALSE(map.ok());
  CHECK_THAT(map.error().message, Catch::Contains("voxels.voxel_m"));
  params = MappingParams{};
  params.mesh.ring_gap_max_m = 0.01;
  REQUIRE_FALSE(VolumetricMap::Create(params).ok());
  params = MappingParams{};
  params.products.profile_step_m = std::nan("");
  REQUIRE_FALSE(VolumetricMap::Create(params).ok());
}

}  // namespace
}  // namespace adit::mapping
