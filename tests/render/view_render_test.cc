// The OSMesa views: a known triangle seen from above shades the picture centre and leaves
// the corners background; orientation of the top view (+x right, +y up); the depth shading
// makes near points brighter than far ones; every bad input (unknown camera, empty cloud,
// NaN point, mesh without faces, bad index, unusable explicit camera) is an error.
#include <catch2/catch.hpp>
#include <cmath>

#include "render/camera.h"
#include "render/view_render.h"

namespace adit::render {
namespace {

bool IsBackground(Rgb c) { return c == kViewBackground; }

TriangleMesh Triangle() {
  TriangleMesh mesh;
  mesh.vertices = {{-1, -1, 0}, {1, -1, 0}, {0, 1, 0}};
  mesh.triangles = {{0, 1, 2}};
  return mesh;
}

ViewParams Small(const std::string& camera) {
  ViewParams p;
  p.width_px = 160;
  p.height_px = 120;
  p.camera_name = camera;
  return p;
}

TEST_CASE("a triangle from above: centre shaded, corners background") {
  Outcome<View> view = RenderMeshView(Triangle(), Small("top"));
  REQUIRE(view.ok());
  const RgbImage& im = view.value().image;
  REQUIRE(im.width == 160);
  REQUIRE(im.height == 120);
  const Rgb centre = im.At(80, 60);
  CHECK_FALSE(IsBackground(centre));
  CHECK(centre.r > 100);  // facing the eye: headlight ~1, rock colour
  CHECK(IsBackground(im.At(0, 0)));
  CHECK(IsBackground(im.At(159, 0)));
  // The apex (0, 1) is at the top: the row just below the top edge is background at its ends
  // and the bottom row (the edge y = -1) is shaded across the middle.
  CHECK(IsBackground(im.At(5, 10)));
  CHECK_FALSE(IsBackground(im.At(80, 110)));
  CHECK_FALSE(view.value().renderer.empty());
}

TEST_CASE("top view: +x is right, +y is up") {
  const Points3f points = {{-1, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}};
  ViewParams p = Small("top");
  p.point_size_px = 5.0f;
  Outcome<View> view = RenderCloudView(points, p);
  REQUIRE(view.ok());
  const RgbImage& im = view.value().image;
  int left = 0, right = 0, top = 0, bottom = 0;
  for (int y = 0; y < im.height; ++y) {
    for (int x = 0; x < im.width; ++x) {
      if (IsBackground(im.At(x, y))) continue;
      left += x < 40;
      right += x > 120;
      top += y < 30;
      bottom += y > 90;
    }
  }
  // Four points, each a 5-pixel square; the x points land left/right, the y points top/bottom.
  CHECK(left > 0);
  CHECK(right > 0);
  CHECK(top > 0);
  CHECK(bottom > 0);
  CHECK(left + right + top + bottom <= 4 * 36);
}

TEST_CASE("depth shading: the nearer point is brighter") {
  const Points3f points = {{0, -5, 0}, {0, 5, 0}};
  Bounds bounds{{0, -5, 0}, {0, 5, 0}};
  const Camera camera{{0, -20, 0}, {0, 0, 0}, {0, 0, 1}, 40.0f};
  const std::vector<std::uint8_t> rgb = CloudColours(points, bounds, camera);
  REQUIRE(rgb.size() == 6);
  CHECK(rgb[0] > rgb[3]);
  CHECK(rgb[2] > rgb[5]);
}

TEST_CASE("every named camera renders a cloud; unknown names are errors") {
  Points3f points;
  for (int i = 0; i < 200; ++i) points.emplace_back(0.1f * i, std::sin(0.1f * i), 0.5f * std::cos(0.05f * i));
  for (const std::string& name : CameraNames()) {
    Outcome<View> view = RenderCloudView(points, Small(name));
    REQUIRE(view.ok());
    int shaded = 0;
    for (std::size_t i = 0; i + 2 < view.value().image.rgb.size(); i += 3) {
      shaded += !IsBackground({view.value().image.rgb[i], view.value().image.rgb[i + 1], view.value().image.rgb[i + 2]});
    }
    INFO(name);
    CHECK(shaded > 20);
  }
  Outcome<View> bad = RenderCloudView(points, Small("fisheye"));
  REQUIRE_FALSE(bad.ok());
  CHECK(bad.error().message.find("unknown camera name 'fisheye'") != std::string::npos);
  CHECK(bad.error().message.find("iso, top, side, along") != std::string::npos);
}

TEST_CASE("bad models are clear errors") {
  CHECK(RenderCloudView({}, Small("iso")).error().message.find("empty") != std::string::npos);
  Points3f nan_cloud = {{0, 0, 0}, {1, NAN, 0}};
  CHECK(RenderCloudView(nan_cloud, Small("iso")).error().message.find("point 1 is not finite") != std::string::npos);
  TriangleMesh no_faces = Triangle();
  no_faces.triangles.clear();
  CHECK(RenderMeshView(no_faces, Small("iso")).error().message.find("no faces") != std::string::npos);
  TriangleMesh bad_index = Triangle();
  bad_index.triangles[0][2] = 7;
  CHECK(RenderMeshView(bad_index, Small("iso")).error().message.find("face 0 names vertex 7 of 3") != std::string::npos);
  TriangleMesh nan_vertex = Triangle();
  nan_vertex.vertices[1].x() = INFINITY;
  CHECK(RenderMeshView(nan_vertex, Small("iso")).error().message.find("vertex 1 is not finite") != std::string::npos);
}

TEST_CASE("unusable explicit cameras and sizes are errors") {
  ViewParams p = Small("iso");
  p.camera = Camera{{0, 0, 5}, {0, 0, 5}, {0, 0, 1}, 40.0f};
  CHECK(RenderMeshView(Triangle(), p).error().message.find("eye is on the target") != std::string::npos);
  p.camera = Camera{{0, 0, 5}, {0, 0, 0}, {0, 0, 1}, 40.0f};
  CHECK(RenderMeshView(Triangle(), p).error().message.find("along the view direction") != std::string::npos);
  p.camera = Camera{{0, -5, 5}, {0, 0, 0}, {0, 0, 1}, 179.0f};
  CHECK(RenderMeshView(Triangle(), p).error().message.find("field of view") != std::string::npos);
  p.camera = Camera{{0, -5, NAN}, {0, 0, 0}, {0, 0, 1}, 40.0f};
  CHECK(RenderMeshView(Triangle(), p).error().message.find("finite") != std::string::npos);
  ViewParams huge = Small("iso");
  huge.width_px = 100000;
  CHECK(RenderMeshView(Triangle(), huge).error().message.find("8192") != std::string::npos);
}

}  // namespace
}  // namespace adit::render

namespace adit::render {
namespace {

TEST_CASE("the along camera follows a drift on a grade") {
  // A 100 m drift, 3 m high, climbing 10 m: the box is 13 m high.
  Points3f points;
  for (int i = 0; i <= 1000; ++i) {
    const float x = 0.1f * i;
    for (float z : {0.0f, 3.0f}) points.emplace_back(x, 0.0f, z + 0.1f * x);
  }
  const Bounds bounds = CloudBounds(points, "test").value();
  const Camera box_only = NamedCamera("along", bounds, 1.5f).value();
  const Camera follows = NamedCamera("along", bounds, 1.5f, &points).value();
  CHECK(box_only.eye.z() == Approx(13.0f * 2.0f / 3.0f));  // above the drift's mouth (0 .. 3 m)
  CHECK(follows.eye.z() == Approx(2.0f).margin(0.35f));     // two-thirds of the mouth's 0 .. ~3.5 m
  CHECK(follows.target.z() == Approx(11.25f).margin(0.3f));  // the far end's middle
  CHECK(follows.eye.x() == Approx(0.0f));
  CHECK(follows.target.x() == Approx(100.0f));
}

}  // namespace
}  // namespace adit::render
