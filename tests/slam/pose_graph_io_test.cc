// Tests of the g2o / TORO reader and writer (slam/pose_graph_io.h): the quirks of real files
// (three-digit exponents, denormals, no VERTEX lines, TORO's information order, comments,
// CRLF), every rejection with its exact "NAME:LINE: why" message, write -> read identity in
// both formats, and the fixture graph (fixtures/graphs/ring.g2o).
#include <catch2/catch.hpp>

#include <string>

#include "slam/pose_graph_io.h"

namespace adit::slam {
namespace {

const std::string kFixture = "fixtures/graphs/ring.g2o";

std::string ErrorOf(const std::string& text) {
  const Outcome<PoseGraph> graph = ParsePoseGraph(text, "t.g2o");
  return graph.ok() ? std::string("(parsed)") : graph.error().message;
}

TEST_CASE("g2o records parse into vertices, edges and a symmetric information matrix") {
  const Outcome<PoseGraph> graph = ParsePoseGraph(
      "VERTEX_SE2 7 1 2 0.5\nVERTEX_SE2 3 0 0 0\nEDGE_SE2 7 3 1 0 0.1 10 1 2 20 3 30\n", "t.g2o");
  REQUIRE(graph.ok());
  const PoseGraph& g = graph.value();
  REQUIRE(g.vertices.size() == 2);
  CHECK(g.vertices[0].id == 7);  // file order, not id order
  CHECK(g.vertices[0].T_world_vertex.yaw_rad == 0.5);
  REQUIRE(g.edges.size() == 1);
  CHECK(g.edges[0].from == 0);
  CHECK(g.edges[0].to == 1);
  Matrix3 expected;
  expected << 10, 1, 2, 1, 20, 3, 2, 3, 30;
  CHECK(g.edges[0].information == expected);
  CHECK(g.has_initial_poses);
}

TEST_CASE("TORO's EDGE2 information order is ff fs ss rr fr sr") {
  const Outcome<PoseGraph> graph =
      ParsePoseGraph("# TORO\nVERTEX2 0 0 0 0\nVERTEX2 1 1 0 0\n#LOOP\nEDGE2 0 1 1 0 0 10 1 20 30 2 3\n", "t.graph");
  REQUIRE(graph.ok());
  Matrix3 expected;
  expected << 10, 1, 2, 1, 20, 3, 2, 3, 30;
  CHECK(graph.value().edges[0].information == expected);
}

TEST_CASE("real-file quirks: three-digit exponents, denormals, CRLF, blank lines, i > j") {
  const Outcome<PoseGraph> graph = ParsePoseGraph(
      "VERTEX_SE2 0 0 0 0\r\n\r\n  \nVERTEX_SE2 1 1.0e+000 0 0\r\n"
      "EDGE_SE2 1 0 -1 0 0 1.071885e+001 0 6.95335e-310 1e1 0 1E+002\r\n",
      "t.g2o");
  REQUIRE(graph.ok());
  const GraphEdge& edge = graph.value().edges[0];
  CHECK(edge.from == 1);
  CHECK(edge.to == 0);
  CHECK(edge.information(0, 0) == 10.71885);
  CHECK(edge.information(0, 2) == 0.0);  // the denormal reads as 0
  CHECK(edge.information(2, 2) == 100.0);
  CHECK(graph.value().vertices[1].T_world_vertex.x_m == 1.0);
}

TEST_CASE("a file without VERTEX lines gets the edges' vertices, sorted, and no initial poses") {
  const Outcome<PoseGraph> graph =
      ParsePoseGraph("EDGE_SE2 5 2 1 0 0 1 0 0 1 0 1\nEDGE_SE2 2 9 1 0 0 1 0 0 1 0 1\n", "t.g2o");
  REQUIRE(graph.ok());
  const PoseGraph& g = graph.value();
  CHECK_FALSE(g.has_initial_poses);
  REQUIRE(g.vertices.size() == 3);
  CHECK(g.vertices[0].id == 2);
  CHECK(g.vertices[1].id == 5);
  CHECK(g.vertices[2].id == 9);
  CHECK(g.edges[0].from == 1);
  CHECK(g.edges[0].to == 0);
}

TEST_CASE("rejections name the file and line and say why") {
  const std::string v01 = "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\n";
  CHECK(ErrorOf(v01 + "FIX 0\n") ==
        "t.g2o:3: unknown record 'FIX' (expected VERTEX_SE2, EDGE_SE2, VERTEX2 or EDGE2)");
  CHECK(ErrorOf("VERTEX_SE2 0 0 0\n") == "t.g2o:1: VERTEX_SE2 needs 4 fields after the tag, found 3");
  CHECK(ErrorOf(v01 + "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1 7\n") ==
        "t.g2o:3: EDGE_SE2 needs 11 fields after the tag, found 12");
  CHECK(ErrorOf("VERTEX_SE2 x 0 0 0\n") == "t.g2o:1: field 1 'x' is not an integer vertex id");
  CHECK(ErrorOf("VERTEX_SE2 0 0 abc 0\n") == "t.g2o:1: field 3 'abc' is not a finite number");
  CHECK(ErrorOf("VERTEX_SE2 0 0 nan 0\n") == "t.g2o:1: field 3 'nan' is not a finite number");
  CHECK(ErrorOf("VERTEX_SE2 0 0 1e400 0\n") == "t.g2o:1: field 3 '1e400' is not a finite number");
  CHECK(ErrorOf("VERTEX_SE2 0 0 +1 0\n") == "t.g2o:1: field 3 '+1' is not a finite number");
  CHECK(ErrorOf(v01 + "VERTEX_SE2 0 5 5 5\n") == "t.g2o:3: vertex 0 defined twice (first on line 1)");
  CHECK(ErrorOf(v01 + "EDGE_SE2 1 1 0 0 0 1 0 0 1 0 1\n") == "t.g2o:3: self-loop edge 1 -> 1");
  CHECK(ErrorOf(v01 + "\nEDGE_SE2 0 4 1 0 0 1 0 0 1 0 1\n") ==
        "t.g2o:4: edge 0 -> 4: vertex 4 has no VERTEX line");
  CHECK(ErrorOf(v01 + "EDGE_SE2 0 1 1 0 0 1 2 0 1 0 1\n") == "t.g2o:3: information matrix is not positive definite");
  CHECK(ErrorOf(v01 + "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 0\n") == "t.g2o:3: information matrix is not positive definite");
}

TEST_CASE("write then read gives the same graph, in g2o and in TORO") {
  const Outcome<PoseGraph> fixture = ReadPoseGraph(kFixture);
  REQUIRE(fixture.ok());
  for (const GraphFormat format : {GraphFormat::kG2o, GraphFormat::kToro}) {
    const std::string text = WritePoseGraph(fixture.value(), format);
    const Outcome<PoseGraph> again = ParsePoseGraph(text, "again");
    REQUIRE(again.ok());
    CHECK(SamePoseGraph(fixture.value(), again.value()));
    CHECK(WritePoseGraph(again.value(), format) == text);
  }
  // A graph without initial poses stays one.
  const Outcome<PoseGraph> bare = ParsePoseGraph("EDGE_SE2 0 1 1 0 -0 1 0 0 1 0 1\n", "t.g2o");
  REQUIRE(bare.ok());
  const Outcome<PoseGraph> bare_again = ParsePoseGraph(WritePoseGraph(bare.value(), GraphFormat::kG2o), "t.g2o");
  REQUIRE(bare_again.ok());
  CHECK(SamePoseGraph(bare.value(), bare_again.value()));
  // SamePoseGraph can fail.
  PoseGraph changed = fixture.value();
  changed.edges[3].information(2, 2) += 1.0;
  CHECK_FALSE(SamePoseGraph(fixture.value(), changed));
}

TEST_CASE("the fixture ring loads with its documented size") {
  const Outcome<PoseGraph> graph = ReadPoseGraph(kFixture);
  REQUIRE(graph.ok());
  CHECK(graph.value().vertices.size() == 434);
  CHECK(graph.value().edges.size() == 459);
  const Outcome<PoseGraph> missing = ReadPoseGraph("fixtures/graphs/no_such.g2o");
  REQUIRE_FALSE(missing.ok());
}

}  // namespace
}  // namespace adit::slam
