// Void volume and profiles from hand-made sections (mapping/void_volume.h): the trapezoid
// rule along the centroid path, Pappus on a bend, profiles at every N m, canonical CSV.
#include <catch2/catch.hpp>
#include <cmath>

#include "mapping/void_volume.h"

namespace adit::mapping {
namespace {

CrossSection Section(const Eigen::Vector3d& centroid, double area, double route_m) {
  CrossSection s;
  s.centroid_map_m = centroid;
  s.origin_map_m = centroid;
  s.area_m2 = area;
  s.route_m = route_m;
  s.width_m = 4.0;
  s.height_m = area / 4.0;
  return s;
}

TEST_CASE("volume: trapezoids between sections; a section without area breaks the chain") {
  std::vector<CrossSection> s;
  for (int i = 0; i <= 10; ++i) s.push_back(Section({0.1 * i, 0, 1}, 8.0 + 0.1 * i, 0.1 * i));
  VoidVolume v = ComputeVoidVolume(s, SectionMeshParams{}, ProductParams{});
  double expected = 0.0;
  for (int i = 0; i < 10; ++i) expected += 0.5 * (s[i].area_m2 + s[i + 1].area_m2) * 0.1;
  CHECK(v.volume_m3 == Approx(expected).epsilon(1e-12));
  CHECK(v.slabs == 10);
  s[5].area_m2 = 0.0;
  v = ComputeVoidVolume(s, SectionMeshParams{}, ProductParams{});
  CHECK(v.slabs == 8);
}

TEST_CASE("volume: on a circular bend the centroid path gives A x the centreline length (Pappus)") {
  std::vector<CrossSection> s;
  const double radius = 20.0, area = 8.8;
  for (int i = 0; i <= 300; ++i) {
    const double a = 0.005 * i;  // 1.5 rad of bend, 0.1 m steps
    s.push_back(Section({radius * std::cos(a), radius * std::sin(a), 1.1}, area, radius * a));
  }
  const VoidVolume v = ComputeVoidVolume(s, SectionMeshParams{}, ProductParams{});
  CHECK(v.volume_m3 == Approx(area * radius * 1.5).epsilon(1e-5));
  CHECK(v.revisit_m == 0.0);
}

TEST_CASE("profiles: the section nearest each 5 m station, CSV in canonical numbers") {
  std::vector<CrossSection> s;
  for (int i = 0; i <= 130; ++i) s.push_back(Section({0.1 * i, 0, 1}, 8.0, 0.1 * i + 0.03));
  const std::vector<SectionProfile> p = SectionProfiles(s, 5.0);
  REQUIRE(p.size() == 4);  // 0, 5, 10 m, and 15 m's nearest within 2.5 m: the last, 13.03 m
  CHECK(p[0].distance_m == Approx(0.03));
  CHECK(p[1].distance_m == Approx(5.03));
  CHECK(p[2].distance_m == Approx(10.03));
  CHECK(p[3].distance_m == Approx(13.03));
  const std::string csv = SectionsCsv({p[0]});
  CHECK(csv == "distance_m,width_m,height_m,area_m2,x_m,y_m,z_m\n0.03,4,2,8,0,0,1\n");
  const std::string elevation = ElevationCsv({ElevationSample{1.5, Eigen::Vector3d(1.5, 0, -0.075), -5.0}});
  CHECK(elevation == "distance_m,x_m,y_m,z_m,grade_pct\n1.5,1.5,0,-0.075,-5\n");
}

}  // namespace
}  // namespace adit::mapping
