// The PLY and PGM readers `adit render` uses: ascii, little- and big-endian PLY with extra
// properties and elements skipped, polygons split into fans; every malformed header or
// body, and counts larger than the file, are errors naming the file and why.
#include <catch2/catch.hpp>
#include <cstring>

#include "render/pgm_reader.h"
#include "render/ply_reader.h"

namespace adit::render {
namespace {

std::string Bytes(const void* data, std::size_t size) { return std::string(static_cast<const char*>(data), size); }

TEST_CASE("ascii PLY: vertices with extra properties, a quad as two triangles") {
  const std::string ply =
      "ply\nformat ascii 1.0\ncomment made by hand\nelement vertex 4\nproperty float x\nproperty uchar red\n"
      "property float y\nproperty double z\nelement face 1\nproperty list uchar int vertex_indices\n"
      "element edge 1\nproperty int a\nproperty int b\nend_header\n"
      "0 255 0 0\n1 0 0 0\n1 0 1 0.5\n0 9 1 -2\n4 0 1 2 3\n0 1\n";
  Outcome<PlyModel> m = ParsePly(ply, "quad.ply");
  REQUIRE(m.ok());
  REQUIRE(m.value().mesh.vertices.size() == 4);
  CHECK(m.value().mesh.vertices[2].z() == 0.5f);
  CHECK(m.value().mesh.vertices[3].z() == -2.0f);
  REQUIRE(m.value().mesh.triangles.size() == 2);
  CHECK(m.value().mesh.triangles[1] == std::array<std::uint32_t, 3>{0, 2, 3});
}

TEST_CASE("binary PLY in both byte orders gives the same cloud") {
  const float little[6] = {1.5f, -2.0f, 3.25f, 4.0f, 5.0f, 6.0f};
  std::string body = Bytes(little, sizeof little);
  std::string big = body;
  for (std::size_t i = 0; i < big.size(); i += 4) std::swap(big[i], big[i + 3]), std::swap(big[i + 1], big[i + 2]);
  const std::string header = "element vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  Outcome<PlyModel> a = ParsePly("ply\nformat binary_little_endian 1.0\n" + header + body, "a.ply");
  Outcome<PlyModel> b = ParsePly("ply\nformat binary_big_endian 1.0\n" + header + big, "b.ply");
  REQUIRE(a.ok());
  REQUIRE(b.ok());
  CHECK(a.value().mesh.vertices == b.value().mesh.vertices);
  CHECK(a.value().mesh.vertices[0].y() == -2.0f);
  CHECK(a.value().mesh.triangles.empty());
}

TEST_CASE("malformed PLY is an error naming why") {
  auto why = [](const std::string& text) {
    Outcome<PlyModel> m = ParsePly(text, "bad.ply");
    return m.ok() ? std::string("ok") : m.error().message;
  };
  CHECK(why("plx\n").find("not a PLY") != std::string::npos);
  CHECK(why("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n").find("no end_header") != std::string::npos);
  CHECK(why("ply\nformat ascii 2.0\nend_header\n").find("bad.ply:2:") != std::string::npos);
  CHECK(why("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n1 2\n")
            .find("no x, y and z") != std::string::npos);
  CHECK(why("ply\nformat binary_little_endian 1.0\nelement vertex 1000000000000\nproperty float x\nproperty float y\n"
            "property float z\nend_header\n0123456789ab")
            .find("claims") != std::string::npos);
  CHECK(why("ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n"
            "1 2 3\n4 5\n")
            .find("vertex 1") != std::string::npos);
  CHECK(why("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
            "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n3 0 1 2\n")
            .find("names vertex 1 of 1") != std::string::npos);
  CHECK(why("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
            "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n2 0 0\n")
            .find("needs 3 vertices") != std::string::npos);
  CHECK(why("ply\nformat ascii 1.0\nelement face 0\nproperty list uchar int vertex_indices\nend_header\n")
            .find("no vertex element") != std::string::npos);
  CHECK(why("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n"
            "nan 0 0\n")
            .find("malformed") != std::string::npos);
  // An element with entries but no properties holds no bytes: an error at once, not a loop
  // over its count (render_ply_fuzz found 9e15 such entries hang the reader; the corpus has
  // that file, fuzz/corpus/render_ply/no_properties_huge_count.ply).
  CHECK(why("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
            "element junk 1000\nend_header\n0 0 0\n")
            .find("element 'junk' has entries but no properties") != std::string::npos);
  // With no entries it is harmless.
  CHECK(why("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
            "element junk 0\nend_header\n0 0 0\n") == "ok");
}

TEST_CASE("PGM: P5 with comments, maxval scaling, and errors") {
  std::string pgm = "P5\n# adit occupancy grid\n3 2\n255\n";
  const unsigned char pixels[6] = {0, 254, 205, 1, 2, 3};
  Outcome<GridImage> g = ParsePgm(pgm + Bytes(pixels, 6), "map.pgm");
  REQUIRE(g.ok());
  CHECK(g.value().width == 3);
  CHECK(g.value().height == 2);
  CHECK(g.value().pixels[1] == 254);
  CHECK(g.value().pixels[5] == 3);
  Outcome<GridImage> scaled = ParsePgm(std::string("P5 1 1 15\n") + '\x0f', "m.pgm");
  REQUIRE(scaled.ok());
  CHECK(scaled.value().pixels[0] == 255);
  CHECK(ParsePgm("P2 1 1 255\n0", "m.pgm").error().message.find("P5") != std::string::npos);
  CHECK(ParsePgm("P5 3 2 255\n12345", "m.pgm").error().message.find("needs 6 bytes") != std::string::npos);
  CHECK(ParsePgm("P5 3 2 65535\n", "m.pgm").error().message.find("maxval") != std::string::npos);
  CHECK(ParsePgm("P5 99999999 2 255\n", "m.pgm").error().message.find("width") != std::string::npos);
}

}  // namespace
}  // namespace adit::render
