// libFuzzer target for the pose graph reader (slam/pose_graph_io.h). Bytes go through
// ParsePoseGraph. Invariants, not just "no crash":
//   - an Error's message is "fuzz.g2o:LINE: ..." with 1 <= LINE <= the number of lines;
//   - otherwise every edge names two different vertices in range, every information matrix
//     is symmetric with a positive diagonal, every number is finite, and the graph written
//     as g2o and as TORO reads back identical (SamePoseGraph), and writes the same bytes again.
// Run: ./fuzz/g2o_fuzz -max_total_time=60 fuzz/corpus/g2o
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "text_error_checks.h"
#include "slam/pose_graph_io.h"

namespace {

constexpr const char* kName = "fuzz.g2o";

[[noreturn]] void Fail(const std::string& why) { adit::fuzz::Fail("g2o_fuzz", why); }

using adit::fuzz::CountLines;

void CheckError(const adit::Error& error, std::string_view text) {
  adit::fuzz::CheckLineError("g2o_fuzz", kName, error, text);
}

bool Finite(const adit::slam::GraphPose& pose) {
  return std::isfinite(pose.x_m) && std::isfinite(pose.y_m) && std::isfinite(pose.yaw_rad);
}

void CheckGraph(const adit::slam::PoseGraph& graph) {
  const std::int64_t n = static_cast<std::int64_t>(graph.vertices.size());
  for (const adit::slam::GraphVertex& vertex : graph.vertices) {
    if (!Finite(vertex.T_world_vertex)) Fail("non-finite vertex pose");
  }
  for (const adit::slam::GraphEdge& edge : graph.edges) {
    if (edge.from < 0 || edge.from >= n || edge.to < 0 || edge.to >= n) Fail("edge vertex out of range");
    if (edge.from == edge.to) Fail("self-loop accepted");
    if (!Finite(edge.T_a_b) || !edge.information.allFinite()) Fail("non-finite edge");
    if (edge.information != edge.information.transpose()) Fail("information not symmetric");
    if (!(edge.information.diagonal().minCoeff() > 0.0)) Fail("information diagonal not positive");
  }
  for (const adit::slam::GraphFormat format : {adit::slam::GraphFormat::kG2o, adit::slam::GraphFormat::kToro}) {
    const std::string text = adit::slam::WritePoseGraph(graph, format);
    const adit::Outcome<adit::slam::PoseGraph> again = adit::slam::ParsePoseGraph(text, kName);
    if (!again.ok()) Fail("written graph does not read back: " + again.error().message);
    if (!adit::slam::SamePoseGraph(graph, again.value())) Fail("write -> read changed the graph");
    if (adit::slam::WritePoseGraph(again.value(), format) != text) Fail("second write differs");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const adit::Outcome<adit::slam::PoseGraph> graph = adit::slam::ParsePoseGraph(text, kName);
  if (graph.ok()) {
    CheckGraph(graph.value());
  } else {
    CheckError(graph.error(), text);
  }
  return 0;
}
