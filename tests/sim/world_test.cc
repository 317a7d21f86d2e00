// Tests sim/world.h, sim/world_builder.h and sim/ray_cast.h: exact distances in simple
// worlds, CastRay2 against a brute-force oracle over all walls, the closedness check, and
// the closed-form 3-D intersections (floor, ceiling, step face, boxes, cylinders, capsules,
// ellipsoids).
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>

#include "sim/random.h"
#include "sim/ray_cast.h"
#include "sim/world.h"
#include "sim/world_builder.h"

namespace adit::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

WorldGeometry BoxWorld(double x0, double y0, double x1, double y1) {
  WorldGeometry g;
  g.source = "box";
  g.walls = {{{x0, y0}, {x1, y0}}, {{x1, y0}, {x1, y1}}, {{x1, y1}, {x0, y1}}, {{x0, y1}, {x0, y0}}};
  g.regions.push_back(HeightRegion{{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, Plane{0, 0, 0}, Plane{2, 0, 0}, Material::kRock, Material::kRock, "box"});
  g.start = Pose2{0.5 * (x0 + x1), 0.5 * (y0 + y1), 0};
  return g;
}

World Build(WorldGeometry g, double cell_m = 1.0) {
  WorldParams params;
  params.grid_cell_m = cell_m;
  Outcome<World> world = World::Build(std::move(g), params);
  if (!world.ok()) FAIL(world.error().message);
  return std::move(world).value();
}

// The oracle: every wall, no grid; a one-sided wall counts only when crossed from its left.
double BruteForce(const World& world, const Point2& o, double dx, double dy, double t_max) {
  double best = t_max;
  for (const WallSegment& s : world.walls()) {
    const double ex = s.b.x_m - s.a.x_m, ey = s.b.y_m - s.a.y_m;
    const double den = dx * ey - dy * ex;
    if (den == 0 || (den < 0 && !s.two_sided)) continue;
    const double wx = s.a.x_m - o.x_m, wy = s.a.y_m - o.y_m;
    const double t = (wx * ey - wy * ex) / den, u = (wx * dy - wy * dx) / den;
    if (t >= 0 && u >= 0 && u <= 1 && t < best) best = t;
  }
  return best;
}

WorldGeometry Mine() {
  WorldBuilder b("mine");
  b.AddDrift({"main", {{0, 0}, {60, 0}, {80, 20}}, {}, 4.0, 2.2});
  b.AddDrift({"branch", {{20, 0}, {20, 32}}, {}, 3.0, 2.0});  // overlaps the panel
  RoomAndPillarSpec rp;
  rp.name = "panel";
  rp.origin = {10, 30};
  b.AddRoomAndPillar(rp);
  b.AddStopping({75, 15}, kPi / 4);
  b.SetStart({5, 0, 0});
  return b.Finish();
}

TEST_CASE("CastRay2 gives exact distances in a box", "[ray_cast]") {
  const World world = Build(BoxWorld(-3, -2, 5, 4));
  const Point2 o{0, 0};
  CHECK(CastRay2(world, o, 1, 0, 100).t == 5.0);
  CHECK(CastRay2(world, o, -1, 0, 100).t == 3.0);
  CHECK(CastRay2(world, o, 0, 1, 100).t == 4.0);
  CHECK(CastRay2(world, o, 0, -1, 100).t == 2.0);
  // Diagonal towards the corner (5, 4): hits x = 5 at t = 5 / cos(a) if that is below 4.
  const double a = 0.3;
  CHECK(CastRay2(world, o, std::cos(a), std::sin(a), 100).t == Approx(5.0 / std::cos(a)).epsilon(1e-14));
  CHECK_FALSE(CastRay2(world, o, 1, 0, 4.9).hit);  // beyond t_max
}

TEST_CASE("CastRay2 agrees with the brute-force oracle", "[ray_cast]") {
  for (const double cell : {0.37, 1.0, 4.0}) {
    const World world = Build(Mine(), cell);
    Rng rng(99);
    int hits = 0;
    for (int i = 0; i < 20000; ++i) {
      const Point2 o{rng.Uniform(-5, 90), rng.Uniform(-5, 70)};
      const double a = rng.Uniform(-kPi, kPi);
      const double dx = std::cos(a), dy = std::sin(a);
      const RayHit2 hit = CastRay2(world, o, dx, dy, 200);
      const double expected = BruteForce(world, o, dx, dy, 200);
      REQUIRE(hit.hit == (expected < 200));
      if (hit.hit) {
        ++hits;
        REQUIRE(hit.t == Approx(expected).margin(1e-12));
      }
    }
    CHECK(hits > 10000);
  }
}

TEST_CASE("CastRay2Until returns CastRay2's hit whenever it is nearer than t_stop", "[ray_cast]") {
  for (const double cell : {0.37, 1.0, 4.0}) {
    const World world = Build(Mine(), cell);
    Rng rng(7);
    int same = 0, beyond = 0;
    for (int i = 0; i < 20000; ++i) {
      const Point2 o{rng.Uniform(-5, 90), rng.Uniform(-5, 70)};
      const double a = rng.Uniform(-kPi, kPi);
      const double t_max = rng.Uniform(0.5, 150.0);
      const RayHit2 full = CastRay2(world, o, std::cos(a), std::sin(a), t_max);
      // t_stop around the hit, from far below to far above it.
      const double t_stop = rng.Uniform(0.0, 1.5) * (full.hit ? full.t : t_max);
      const RayHit2 until = CastRay2Until(world, o, std::cos(a), std::sin(a), t_max, t_stop);
      if (full.hit && full.t * (1 + 1e-6) + 1e-9 <= t_stop) {
        REQUIRE(until.hit);
        REQUIRE(std::memcmp(&until.t, &full.t, sizeof(double)) == 0);
        REQUIRE(until.segment == full.segment);
        ++same;
      } else {
        const bool unchanged = until.hit == full.hit && std::memcmp(&until.t, &full.t, sizeof(double)) == 0 &&
                               until.segment == full.segment;
        REQUIRE((!until.hit || until.t > t_stop || unchanged));
        ++beyond;
      }
    }
    CHECK(same > 1000);
    CHECK(beyond > 1000);
  }
}

TEST_CASE("Builder joins drifts: junction open and dead ends and stopping closed", "[world]") {
  const World world = Build(Mine());
  // From the main drift up the branch: through the junction to the panel's pillar at y=35.
  const RayHit2 up = CastRay2(world, {20, 0}, 0, 1, 200);
  REQUIRE(up.hit);
  CHECK(up.t == Approx(35.0).margin(1e-9));  // panel pillars start at y = 30 + 5
  // The dead end of the main drift at x = 0.
  CHECK(CastRay2(world, {5, 0}, -1, 0, 200).t == Approx(5.0).margin(1e-12));
  // Along the main drift: the branch opening does not stop the ray; the bend's bevel does.
  const RayHit2 along = CastRay2(world, {5, 1.9}, 1, 0, 200);
  REQUIRE(along.hit);
  CHECK(along.t > 55.0);
  // The stopping closes the second leg at (75, 15).
  const RayHit2 leg = CastRay2(world, {65, 5}, std::sqrt(0.5), std::sqrt(0.5), 200);
  REQUIRE(leg.hit);
  CHECK(world.walls()[leg.segment].material == Material::kStopping);
  CHECK(leg.t == Approx(std::hypot(10.0, 10.0)).margin(1e-9));
}

TEST_CASE("Room and pillar: entries and cross-cuts run through and loop round the pillars", "[world]") {
  WorldBuilder b("panel");
  RoomAndPillarSpec rp;  // 3 x 2 pillars of 8 m, entries 5 m: 44 x 31 m
  rp.origin = {0, 0};
  b.AddRoomAndPillar(rp);
  b.SetStart({2.5, 2.5, 0});
  const World world = Build(b.Finish());
  // Along the middle entry (y = 15.5) from the west wall to the east wall: 44 m clear.
  CHECK(CastRay2(world, {0.5, 15.5}, 1, 0, 100).t == Approx(43.5).margin(1e-12));
  // Along a cross-cut (x = 15.5) from the south wall to the north wall.
  CHECK(CastRay2(world, {15.5, 0.5}, 0, 1, 100).t == Approx(30.5).margin(1e-12));
  // From inside an entry towards a pillar face: pillar (5..13, 5..13).
  CHECK(CastRay2(world, {9, 2.5}, 0, 1, 100).t == Approx(2.5).margin(1e-12));
  // The floor and roof cover the whole section.
  double floor = -1, roof = -1;
  CHECK(world.FloorAt(40, 28, &floor));
  CHECK(world.CeilingAt(40, 28, &roof));
  CHECK(floor == 0.0);
  CHECK(roof == Approx(2.2));
}

TEST_CASE("A world with a gap or a start outside is not closed", "[world]") {
  WorldGeometry open = BoxWorld(0, 0, 4, 4);
  open.walls[1].b.y_m = 3.0;  // a 1 m gap in the east wall
  const Outcome<World> w1 = World::Build(open);
  REQUIRE_FALSE(w1.ok());
  CHECK(w1.error().message.find("box: world is not closed") == 0);
  CHECK(w1.error().message.find("free end at (4, 3)") != std::string::npos);
  WorldGeometry outside = BoxWorld(0, 0, 4, 4);
  outside.start = Pose2{10, 10, 0};
  const Outcome<World> w2 = World::Build(outside);
  REQUIRE_FALSE(w2.ok());
  CHECK(w2.error().message.find("escapes") != std::string::npos);
  WorldGeometry clockwise = BoxWorld(0, 0, 4, 4);  // walls the wrong way round: rock inside
  for (WallSegment& w : clockwise.walls) std::swap(w.a, w.b);
  CHECK(World::Build(clockwise).error().message.find("escapes") != std::string::npos);
  WorldGeometry bad_region = BoxWorld(0, 0, 4, 4);
  std::swap(bad_region.regions[0].polygon[0], bad_region.regions[0].polygon[2]);
  bad_region.regions[0].polygon = {{0, 0}, {0, 4}, {4, 4}, {4, 0}};  // clockwise
  CHECK(World::Build(bad_region).error().message.find("not convex counter-clockwise") != std::string::npos);
}

TEST_CASE("CastRay3 hits floor and ceiling and a step's face exactly", "[ray_cast]") {
  WorldBuilder b("slope");
  b.AddDrift({"d", {{0, 0}, {40, 0}}, {0.0, 4.0}, 4.0, 2.0});  // floor rises 0.1 m per m
  b.AddStep({{20, -2}, {30, -2}, {30, 2}, {20, 2}}, 3.0);
  b.SetStart({2, 0, 0});
  const World world = Build(b.Finish());
  const Eigen::Vector3d o(10, 0, 1.5);  // floor 1.0, ceiling 3.0 here
  RayHit3 down = CastRay3(world, o, -Eigen::Vector3d::UnitZ(), 100);
  CHECK(down.kind == HitKind::kFloor);
  CHECK(down.t == Approx(0.5).margin(1e-12));
  RayHit3 up = CastRay3(world, o, Eigen::Vector3d::UnitZ(), 100);
  CHECK(up.kind == HitKind::kCeiling);
  CHECK(up.t == Approx(1.5).margin(1e-12));
  // Horizontal at z = 1.5: the sloped floor reaches 1.5 at x = 15 first.
  RayHit3 fwd = CastRay3(world, o, Eigen::Vector3d::UnitX(), 100);
  CHECK(fwd.kind == HitKind::kFloor);
  CHECK(fwd.t == Approx(5.0).margin(1e-9));
  // Horizontal at z = 2.5 from x = 18: the floor is 1.8..2.5 before the step at x = 20 (z 3).
  RayHit3 face = CastRay3(world, Eigen::Vector3d(18, 0, 2.5), Eigen::Vector3d::UnitX(), 100);
  CHECK(face.kind == HitKind::kRegionFace);
  CHECK(face.t == Approx(2.0).margin(1e-12));
  CHECK(face.normal.x() == Approx(-1.0));
}

TEST_CASE("Closed-form shape intersections", "[ray_cast]") {
  const Eigen::Vector3d o(0, 0, 0), x = Eigen::Vector3d::UnitX();
  Eigen::Vector3d n;
  const Box box{Eigen::Vector3d(5, 0, 0), Eigen::Vector3d(1, 1, 1), kPi / 4};
  CHECK(IntersectShape(box, o, x, 100, &n) == Approx(5 - std::sqrt(2.0)).margin(1e-12));
  CHECK(IntersectShape(Cylinder{5, 0, 0.5, -1, 1}, o, x, 100, &n) == Approx(4.5).margin(1e-12));
  CHECK(n.x() == Approx(-1.0));
  CHECK(IntersectShape(Cylinder{5, 0, 0.5, 0.1, 1}, o, x, 100, &n) < 0);  // passes under it
  const Capsule beam{Eigen::Vector3d(5, -2, -1), Eigen::Vector3d(5, 2, 1), 0.2};
  CHECK(IntersectShape(beam, o, x, 100, &n) == Approx(4.8).margin(1e-12));
  const Ellipsoid pile{Eigen::Vector3d(5, 0, 0), Eigen::Vector3d(2, 1, 1), kPi / 2};  // long axis along y
  CHECK(IntersectShape(pile, o, x, 100, &n) == Approx(4.0).margin(1e-12));
  CHECK(IntersectShape(pile, o, x, 3.9, &n) < 0);
}

// Bit-for-bit equality of two hits (memcmp on the doubles: == would let -0.0 match 0.0).
bool SameBits(const RayHit3& a, const RayHit3& b) {
  return a.kind == b.kind && std::memcmp(&a.t, &b.t, sizeof(double)) == 0 &&
         std::memcmp(a.normal.data(), b.normal.data(), 3 * sizeof(double)) == 0 && a.material == b.material &&
         a.index == b.index;
}

// A mine with every kind of region and obstacle: sloped drifts, a bend, a step, a low
// ceiling, water, a beam, rubble, rails, a yawed box, a cylinder and a yawed ellipsoid.
WorldGeometry FurnishedMine() {
  WorldBuilder b("furnished");
  b.AddDrift({"main", {{0, 0}, {60, 0}, {80, 20}}, {0.0, 1.5, 0.5}, 4.0, 2.2});
  b.AddDrift({"branch", {{20, 0}, {20, 32}}, {}, 3.0, 2.0});
  b.AddStep({{30, -2}, {34, -2}, {34, 2}, {30, 2}}, 1.2);
  b.AddLowCeiling({{40, -2}, {44, -2}, {44, 2}, {40, 2}}, 1.5);
  b.AddWater({{50, -2}, {54, -2}, {54, 2}, {50, 2}}, 1.3, Material::kSpecular);
  b.AddBeam(Eigen::Vector3d(25, -2, 0.3), Eigen::Vector3d(26, 2, 0.9), 0.12);
  b.AddRubble({70, 10}, 1.0, 4.0, 2.0, 1.0, 0.6);
  b.AddRails({{2, -0.5}, {18, -0.5}}, 0.0);
  b.AddObstacle(Obstacle{Box{Eigen::Vector3d(10, 1, 0.5), Eigen::Vector3d(0.5, 0.3, 0.5), 0.4}, Material::kRock, false, "box"});
  b.AddObstacle(Obstacle{Cylinder{20, 15, 0.3, 0.0, 1.5}, Material::kSteel, false, "prop"});
  b.AddObstacle(Obstacle{Ellipsoid{Eigen::Vector3d(20, 25, 0.0), Eigen::Vector3d(1.5, 0.8, 0.6), 1.0}, Material::kRubble, false, "pile"});
  b.SetStart({5, 0, 0});
  return b.Finish();
}

TEST_CASE("CastRay3's bounding-box culling changes no bit of any hit", "[ray_cast]") {
  const World world = Build(FurnishedMine());
  REQUIRE(world.obstacles().size() >= 5);
  REQUIRE(world.region_culls().size() == world.regions().size());
  REQUIRE(world.obstacle_boxes().size() == world.obstacles().size());
  Rng rng(2026);
  int obstacle_hits = 0, region_hits = 0, wall_hits = 0, misses = 0;
  for (int i = 0; i < 200000; ++i) {
    // Origins mostly inside the mine (near the floor, where the sensors are), some anywhere
    // in its box; directions uniform on the sphere, a few exactly vertical or level.
    const bool inside = i % 4 != 0;
    const Eigen::Vector3d o = inside ? Eigen::Vector3d(rng.Uniform(0, 80), rng.Uniform(-2, 2), rng.Uniform(0.0, 2.5))
                                     : Eigen::Vector3d(rng.Uniform(-10, 90), rng.Uniform(-10, 40), rng.Uniform(-3, 5));
    Eigen::Vector3d d(rng.Gaussian(), rng.Gaussian(), rng.Gaussian());
    if (i % 50 == 0) d = Eigen::Vector3d(0, 0, rng.Bernoulli(0.5) ? 1.0 : -1.0);
    if (i % 50 == 1) d.z() = 0.0;
    d.normalize();
    const double t_max = rng.Bernoulli(0.1) ? rng.Uniform(0.0, 1.0) : rng.Uniform(1.0, 100.0);
    const RayHit3 fast = CastRay3(world, o, d, t_max);
    const RayHit3 slow = CastRay3Unculled(world, o, d, t_max);
    if (!SameBits(fast, slow)) {
      FAIL("ray " << i << " from (" << o.transpose() << ") along (" << d.transpose() << "): culled kind "
                  << int(fast.kind) << " t " << fast.t << ", unculled kind " << int(slow.kind) << " t " << slow.t);
    }
    switch (slow.kind) {
      case HitKind::kObstacle: ++obstacle_hits; break;
      case HitKind::kWall: ++wall_hits; break;
      case HitKind::kNone: ++misses; break;
      default: ++region_hits; break;
    }
  }
  // The rays exercise every branch, so equality is not vacuous.
  CHECK(obstacle_hits > 200);
  CHECK(region_hits > 1000);
  CHECK(wall_hits > 1000);
  CHECK(misses > 100);
}

TEST_CASE("Culling keeps a ray that grazes an obstacle's bounding box", "[ray_cast]") {
  // A cylinder and a ray along its side, level with its top cap: the exact test decides.
  WorldGeometry g = BoxWorld(-10, -10, 10, 10);
  g.obstacles.push_back(Obstacle{Cylinder{5, 0, 0.5, 0.0, 1.0}, Material::kSteel, false, "prop"});
  const World world = Build(g);
  for (const double y : {0.5, std::nextafter(0.5, 0.0), std::nextafter(0.5, 1.0), 0.5 + 0.5 * kCullMargin_m}) {
    for (const double z : {1.0, std::nextafter(1.0, 2.0), 0.5}) {
      const Eigen::Vector3d o(0, y, z), d = Eigen::Vector3d::UnitX();
      CHECK(SameBits(CastRay3(world, o, d, 20), CastRay3Unculled(world, o, d, 20)));
    }
  }
}

}  // namespace
}  // namespace adit::sim
