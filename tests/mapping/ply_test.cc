// PLY writer and reader (mapping/ply.h): byte-exact round trips, the header a viewer reads,
// ASCII files as other tools write them, and every bad input an error naming where.
#include <catch2/catch.hpp>
#include <cmath>

#include "io/byte_io.h"
#include "mapping/ply.h"

namespace adit::mapping {
namespace {

TriangleMesh Tetrahedron() {
  TriangleMesh m;
  m.vertices_m = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1.25}};
  m.faces = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  return m;
}

TEST_CASE("ply: a mesh round-trips byte for byte, header as documented") {
  Outcome<std::string> bytes = MeshPlyBytes(Tetrahedron());
  REQUIRE(bytes.ok());
  const std::string header =
      "ply\nformat binary_little_endian 1.0\ncomment adit volumetric map: map frame, metres\nelement vertex 4\n"
      "property float x\nproperty float y\nproperty float z\nelement face 4\nproperty list uchar uint vertex_indices\n"
      "end_header\n";
  CHECK(bytes.value().substr(0, header.size()) == header);
  CHECK(bytes.value().size() == header.size() + 4 * 12 + 4 * 13);
  Outcome<TriangleMesh> back = ParsePly(bytes.value(), "t.ply");
  REQUIRE(back.ok());
  CHECK(back.value().faces == Tetrahedron().faces);
  CHECK(back.value().vertices_m[3].z() == 1.25);
  Outcome<std::string> again = MeshPlyBytes(back.value());
  REQUIRE(again.ok());
  CHECK(again.value() == bytes.value());
}

TEST_CASE("ply: a cloud round-trips byte for byte") {
  PointCloud3 cloud;
  for (int i = 0; i < 100; ++i) cloud.points_m.push_back({0.1 * i, -1000.0 + i, std::sqrt(i + 0.5)});
  Outcome<std::string> bytes = CloudPlyBytes(cloud);
  REQUIRE(bytes.ok());
  CHECK(bytes.value().find("element face") == std::string::npos);
  Outcome<TriangleMesh> back = ParsePly(bytes.value(), "c.ply");
  REQUIRE(back.ok());
  REQUIRE(back.value().vertices_m.size() == 100);
  CHECK(back.value().faces.empty());
  Outcome<std::string> again = CloudPlyBytes(PointCloud3{back.value().vertices_m});
  REQUIRE(again.ok());
  CHECK(again.value() == bytes.value());
}

TEST_CASE("ply: ASCII with extra properties and elements, as other tools write") {
  const std::string text =
      "ply\r\nformat ascii 1.0\ncomment made by hand\nobj_info x\nelement vertex 3\nproperty double x\nproperty double y\n"
      "property double z\nproperty uchar red\nelement face 1\nproperty list uchar int vertex_indices\nproperty float q\n"
      "element edge 1\nproperty int a\nproperty int b\nend_header\n0 0 0 255\n1 0 0 0\n0 1 0.5 7\n3 0 1 2 0.25\n0 1\n";
  Outcome<TriangleMesh> m = ParsePly(text, "a.ply");
  REQUIRE(m.ok());
  CHECK(m.value().vertices_m.size() == 3);
  CHECK(m.value().vertices_m[2].z() == 0.5);
  REQUIRE(m.value().faces.size() == 1);
  CHECK(m.value().faces[0][2] == 2);
}

TEST_CASE("ply: writer errors name the problem") {
  CHECK_THAT(CloudPlyBytes(PointCloud3{}).error().message, Catch::Contains("empty"));
  PointCloud3 nan_cloud;
  nan_cloud.points_m = {{0, 0, 0}, {std::nan(""), 0, 0}};
  CHECK_THAT(CloudPlyBytes(nan_cloud).error().message, Catch::Contains("point 1 is not finite"));
  TriangleMesh no_faces = Tetrahedron();
  no_faces.faces.clear();
  CHECK_THAT(MeshPlyBytes(no_faces).error().message, Catch::Contains("no faces"));
  TriangleMesh bad_index = Tetrahedron();
  bad_index.faces[2][1] = 4;
  CHECK_THAT(MeshPlyBytes(bad_index).error().message, Catch::Contains("face 2 names vertex 4"));
  TriangleMesh far = Tetrahedron();
  far.vertices_m[0].x() = 1e39;
  CHECK_THAT(MeshPlyBytes(far).error().message, Catch::Contains("range of a PLY float"));
}

TEST_CASE("ply: reader errors name where and why") {
  const std::string good = MeshPlyBytes(Tetrahedron()).value();
  auto error_of = [](const std::string& bytes) {
    Outcome<TriangleMesh> m = ParsePly(bytes, "x.ply");
    REQUIRE_FALSE(m.ok());
    return m.error().message;
  };
  CHECK_THAT(error_of("hello"), Catch::Contains("not a PLY file"));
  CHECK_THAT(error_of("ply\nformat binary_big_endian 1.0\nend_header\n"), Catch::Contains("big_endian is not supported"));
  CHECK_THAT(error_of("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n1\n"),
             Catch::Contains("lacks x, y or z"));
  CHECK_THAT(error_of("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"),
             Catch::Contains("no end_header"));
  CHECK_THAT(error_of(good.substr(0, good.size() - 5)), Catch::Contains("ends inside the data"));
  CHECK_THAT(error_of(good + "x"), Catch::Contains("1 bytes after the last element"));
  std::string huge = good;
  huge.replace(huge.find("vertex 4"), 8, "vertex 999999999");
  CHECK_THAT(error_of(huge), Catch::Contains("too short"));
  std::string bad_index = good;
  bad_index[bad_index.size() - 4] = 9;  // last face, last index
  CHECK_THAT(error_of(bad_index), Catch::Contains("index 9 names no vertex"));
  std::string nan_vertex = good;
  const float nan = std::nanf("");
  std::memcpy(&nan_vertex[good.find("end_header\n") + 11], &nan, 4);
  CHECK_THAT(error_of(nan_vertex), Catch::Contains("vertex 0 is not finite"));
  CHECK_THAT(error_of("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
                      "end_header\nnan 0 0\n"),
             Catch::Contains("not a finite number"));
  CHECK_THAT(error_of("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                      "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0 1 0 0 0 1 0 4 0 1 2 0\n"),
             Catch::Contains("only triangles"));
  // Fuzz finding: an ASCII list length beyond its uchar type (was undefined behaviour).
  CHECK_THAT(error_of("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                      "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0 1 0 0 0 1 0 3000000000000000000 0\n"),
             Catch::Contains("does not fit its type"));
  CHECK_THAT(error_of("ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n3 0 1 2\n"),
             Catch::Contains("before the vertex element"));
}

}  // namespace
}  // namespace adit::mapping
