// Tests of io/map_writers.h: exact TUM, PGM and map_server YAML bytes for small inputs, a
// TUM round trip, and a PNG that carries the right signature and size and is deterministic.
#include "io/map_writers.h"

#include <cmath>

#include <catch2/catch.hpp>

namespace adit {
namespace {

GridImage TwoByTwo() {
  GridImage image;
  image.width = 2;
  image.height = 2;
  image.resolution_m = 0.05;
  image.origin_x_m = -1.5;
  image.origin_y_m = 2.25;
  image.pixels = {kPixelOccupied, kPixelFree, kPixelUnknown, kPixelFree};
  return image;
}

TEST_CASE("tum: exact text from integer microseconds") {
  const std::vector<StampedPose> trajectory = {{976052896784509, {1.0, -2.5, 0.0}}, {5, {0.25, 0.0, 1.0}}};
  const std::string text = TumText(trajectory);
  CHECK(text ==
        "976052896.784509 1 -2.5 0 0 0 0 1\n"
        "0.000005 0.25 0 0 0 0 0.479425538604203 0.8775825618903728\n");
}

TEST_CASE("tum: parse gives back times exactly and yaws to rounding") {
  const std::vector<StampedPose> trajectory = {{1232658478161285, {3.0, 4.0, -3.0}}, {1232658479000000, {0.0, 0.0, 2.0}}};
  Outcome<std::vector<StampedPose>> parsed = ParseTum("# header\n" + TumText(trajectory), "t.tum");
  REQUIRE(parsed.ok());
  REQUIRE(parsed.value().size() == 2);
  for (int i = 0; i < 2; ++i) {
    CHECK(parsed.value()[i].time_us == trajectory[i].time_us);
    CHECK(parsed.value()[i].T_map_base.x_m == trajectory[i].T_map_base.x_m);
    CHECK(parsed.value()[i].T_map_base.yaw_rad == Approx(trajectory[i].T_map_base.yaw_rad).margin(1e-12));
  }
  Outcome<std::vector<StampedPose>> bad = ParseTum("1 2 3\n", "t.tum");
  REQUIRE_FALSE(bad.ok());
  CHECK(bad.error().message.find("t.tum:1:") == 0);
  // A stamp whose microseconds overflow (or lose exactness in) the integer time: an error.
  Outcome<std::vector<StampedPose>> far = ParseTum("0 0 0 0 0 0 0 1\n1e300 0 0 0 0 0 0 1\n", "t.tum");
  REQUIRE_FALSE(far.ok());
  CHECK(far.error().message.find("t.tum:2: time stamp 1e300 s is out of range") == 0);
  CHECK(ParseTum("-8.9e9 0 0 0 0 0 0 1\n", "t.tum").ok());
  // Finite fields whose products overflow (inf - inf): no yaw, an error, never a NaN pose.
  Outcome<std::vector<StampedPose>> huge = ParseTum("0 0 0 0 -1e200 1e200 1e200 1e200\n", "t.tum");
  REQUIRE_FALSE(huge.ok());
  CHECK(huge.error().message.find("t.tum:1: the quaternion") == 0);
}

TEST_CASE("pgm: P5 header then rows from the top") {
  const std::string bytes = PgmBytes(TwoByTwo());
  const std::string header = "P5\n# adit occupancy grid\n2 2\n255\n";
  REQUIRE(bytes.size() == header.size() + 4);
  CHECK(bytes.substr(0, header.size()) == header);
  CHECK(static_cast<unsigned char>(bytes[header.size() + 0]) == 0);
  CHECK(static_cast<unsigned char>(bytes[header.size() + 1]) == 254);
  CHECK(static_cast<unsigned char>(bytes[header.size() + 2]) == 205);
}

TEST_CASE("yaml: map_server fields") {
  CHECK(MapServerYaml(TwoByTwo(), "map.pgm") ==
        "image: map.pgm\nresolution: 0.05\norigin: [-1.5, 2.25, 0]\nnegate: 0\n"
        "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
}

TEST_CASE("png: signature, size in IHDR, deterministic") {
  Outcome<std::string> png = PngBytes(TwoByTwo());
  REQUIRE(png.ok());
  const std::string& b = png.value();
  REQUIRE(b.size() > 33);
  CHECK(b.substr(0, 8) == std::string("\x89PNG\r\n\x1a\n", 8));
  CHECK(b.substr(12, 4) == "IHDR");
  CHECK(b.substr(16, 8) == std::string("\0\0\0\x02\0\0\0\x02", 8));
  CHECK(b[24] == 8);  // bit depth
  CHECK(b[25] == 0);  // grey
  CHECK(PngBytes(TwoByTwo()).value() == b);
}

}  // namespace
}  // namespace adit
