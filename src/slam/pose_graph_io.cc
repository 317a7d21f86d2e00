#include "slam/pose_graph_io.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <map>
#include <vector>

#include <Eigen/Cholesky>

#include "io/file.h"

namespace adit::slam {
namespace {

enum class RecordKind { kVertex, kEdge };

struct PendingEdge {
  std::int64_t from_id = 0;
  std::int64_t to_id = 0;
  GraphEdge edge;
  std::int64_t line = 0;
};

struct RecordSpec {
  const char* tag;
  RecordKind kind;
  GraphFormat format;
};

constexpr RecordSpec kRecords[] = {
    {"VERTEX_SE2", RecordKind::kVertex, GraphFormat::kG2o},
    {"EDGE_SE2", RecordKind::kEdge, GraphFormat::kG2o},
    {"VERTEX2", RecordKind::kVertex, GraphFormat::kToro},
    {"EDGE2", RecordKind::kEdge, GraphFormat::kToro},
};

Error LineError(const std::string& name, std::int64_t line, const std::string& why) {
  return Error{name + ":" + std::to_string(line) + ": " + why};
}

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

std::vector<std::string_view> SplitFields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && IsSpace(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !IsSpace(line[i])) ++i;
    if (i > start) fields.push_back(line.substr(start, i - start));
  }
  return fields;
}

// Shortens a field for an error message (fuzzed input can be long and binary).
std::string Quote(std::string_view field) {
  std::string text;
  for (char c : field.substr(0, 32)) text += (c >= 0x20 && c < 0x7f) ? c : '?';
  return "'" + text + (field.size() > 32 ? "...'" : "'");
}

bool ParseId(std::string_view field, std::int64_t* id) {
  const char* end = field.data() + field.size();
  const std::from_chars_result result = std::from_chars(field.data(), end, *id);
  return result.ec == std::errc() && result.ptr == end;
}

// A finite double; subnormals read as 0 (FRH's 6.95335e-310 garbage, SOURCES.md 3b).
bool ParseNumber(std::string_view field, double* value) {
  const char* end = field.data() + field.size();
  const std::from_chars_result result = std::from_chars(field.data(), end, *value);
  if (result.ptr != end || field.empty()) return false;
  if (result.ec == std::errc::result_out_of_range) {
    // from_chars leaves *value untouched; a negative exponent means underflow, which reads
    // as 0 like a subnormal; anything else overflowed and is not finite.
    const std::size_t e = field.find_first_of("eE");
    if (e == std::string_view::npos || e + 1 >= field.size() || field[e + 1] != '-') return false;
    *value = 0.0;
  } else if (result.ec != std::errc()) {
    return false;
  }
  if (!std::isfinite(*value)) return false;
  if (std::fpclassify(*value) == FP_SUBNORMAL) *value = 0.0;
  return true;
}

struct ParseState {
  const std::string& name;
  std::vector<GraphVertex> vertices;
  std::map<std::int64_t, std::int64_t> vertex_line_by_id;
  std::vector<PendingEdge> edges;
};

Status ParseRecord(const RecordSpec& spec, const std::vector<std::string_view>& fields, std::int64_t line,
                   ParseState* state) {
  const std::size_t expected = spec.kind == RecordKind::kVertex ? 4 : 11;
  if (fields.size() - 1 != expected) {
    return LineError(state->name, line, std::string(spec.tag) + " needs " + std::to_string(expected) +
                                            " fields after the tag, found " + std::to_string(fields.size() - 1));
  }
  const std::size_t id_count = spec.kind == RecordKind::kVertex ? 1 : 2;
  std::int64_t ids[2] = {0, 0};
  for (std::size_t k = 0; k < id_count; ++k) {
    if (!ParseId(fields[1 + k], &ids[k])) {
      return LineError(state->name, line, "field " + std::to_string(1 + k) + " " + Quote(fields[1 + k]) +
                                              " is not an integer vertex id");
    }
  }
  double numbers[9] = {};
  for (std::size_t k = 1 + id_count; k < fields.size(); ++k) {
    if (!ParseNumber(fields[k], &numbers[k - 1 - id_count])) {
      return LineError(state->name, line, "field " + std::to_string(k) + " " + Quote(fields[k]) +
                                              " is not a finite number");
    }
  }
  if (spec.kind == RecordKind::kVertex) {
    const auto [it, inserted] = state->vertex_line_by_id.emplace(ids[0], line);
    if (!inserted) {
      return LineError(state->name, line, "vertex " + std::to_string(ids[0]) + " defined twice (first on line " +
                                              std::to_string(it->second) + ")");
    }
    state->vertices.push_back(GraphVertex{ids[0], GraphPose{numbers[0], numbers[1], numbers[2]}});
    return std::nullopt;
  }
  if (ids[0] == ids[1]) {
    return LineError(state->name, line, "self-loop edge " + std::to_string(ids[0]) + " -> " + std::to_string(ids[1]));
  }
  PendingEdge pending;
  pending.from_id = ids[0];
  pending.to_id = ids[1];
  pending.line = line;
  pending.edge.T_a_b = GraphPose{numbers[0], numbers[1], numbers[2]};
  const double* info = numbers + 3;
  Matrix3 information;
  if (spec.format == GraphFormat::kG2o) {  // I11 I12 I13 I22 I23 I33
    information << info[0], info[1], info[2], info[1], info[3], info[4], info[2], info[4], info[5];
  } else {  // TORO: ff fs ss rr fr sr = I11 I12 I22 I33 I13 I23
    information << info[0], info[1], info[4], info[1], info[2], info[5], info[4], info[5], info[3];
  }
  const Eigen::LLT<Matrix3> llt(information);
  if (llt.info() != Eigen::Success) {
    return LineError(state->name, line, "information matrix is not positive definite");
  }
  pending.edge.information = information;
  state->edges.push_back(pending);
  return std::nullopt;
}

// Turns edge ids into vertex indices; creates the vertices when the file had none.
Status ResolveEdges(ParseState* state, PoseGraph* graph) {
  graph->has_initial_poses = !state->vertices.empty() || state->edges.empty();
  if (state->vertices.empty()) {
    std::map<std::int64_t, std::int64_t> first_line_by_id;
    for (const PendingEdge& pending : state->edges) {
      first_line_by_id.emplace(pending.from_id, pending.line);
      first_line_by_id.emplace(pending.to_id, pending.line);
    }
    for (const auto& [id, line] : first_line_by_id) state->vertices.push_back(GraphVertex{id, GraphPose{}});
  }
  std::map<std::int64_t, std::int64_t> index_by_id;
  for (std::size_t i = 0; i < state->vertices.size(); ++i) {
    index_by_id.emplace(state->vertices[i].id, static_cast<std::int64_t>(i));
  }
  graph->vertices = std::move(state->vertices);
  graph->edges.reserve(state->edges.size());
  for (PendingEdge& pending : state->edges) {
    for (const std::int64_t id : {pending.from_id, pending.to_id}) {
      if (index_by_id.count(id) == 0) {
        return LineError(state->name, pending.line, "edge " + std::to_string(pending.from_id) + " -> " +
                                                        std::to_string(pending.to_id) + ": vertex " +
                                                        std::to_string(id) + " has no VERTEX line");
      }
    }
    pending.edge.from = index_by_id.at(pending.from_id);
    pending.edge.to = index_by_id.at(pending.to_id);
    graph->edges.push_back(pending.edge);
  }
  return std::nullopt;
}

void AppendNumber(double value, std::string* out) {
  char buffer[64];
  const std::to_chars_result result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out->append(buffer, result.ptr);
}

void AppendPose(const GraphPose& pose, std::string* out) {
  for (const double value : {pose.x_m, pose.y_m, pose.yaw_rad}) {
    *out += ' ';
    AppendNumber(value, out);
  }
}

}  // namespace

Outcome<PoseGraph> ParsePoseGraph(std::string_view text, const std::string& name) {
  ParseState state{name, {}, {}, {}};
  std::int64_t line = 0;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line_text = text.substr(start, end - start);
    start = end + 1;
    ++line;
    const std::vector<std::string_view> fields = SplitFields(line_text);
    if (fields.empty() || fields[0][0] == '#') continue;
    const RecordSpec* spec = nullptr;
    for (const RecordSpec& candidate : kRecords) {
      if (fields[0] == candidate.tag) spec = &candidate;
    }
    if (spec == nullptr) {
      return LineError(name, line, "unknown record " + Quote(fields[0]) +
                                       " (expected VERTEX_SE2, EDGE_SE2, VERTEX2 or EDGE2)");
    }
    if (Status status = ParseRecord(*spec, fields, line, &state)) return *status;
  }
  PoseGraph graph;
  if (Status status = ResolveEdges(&state, &graph)) return *status;
  return graph;
}

Outcome<PoseGraph> ReadPoseGraph(const std::string& path) {
  Outcome<std::string> text = ReadFile(path);
  if (!text.ok()) return text.error();
  return ParsePoseGraph(text.value(), path);
}

std::string WritePoseGraph(const PoseGraph& graph, GraphFormat format) {
  const bool g2o = format == GraphFormat::kG2o;
  std::string out;
  if (graph.has_initial_poses) {
    for (const GraphVertex& vertex : graph.vertices) {
      out += g2o ? "VERTEX_SE2 " : "VERTEX2 ";
      out += std::to_string(vertex.id);
      AppendPose(vertex.T_world_vertex, &out);
      out += '\n';
    }
  }
  for (const GraphEdge& edge : graph.edges) {
    out += g2o ? "EDGE_SE2 " : "EDGE2 ";
    out += std::to_string(graph.vertices[edge.from].id) + ' ' + std::to_string(graph.vertices[edge.to].id);
    AppendPose(edge.T_a_b, &out);
    const Matrix3& I = edge.information;
    const double g2o_order[6] = {I(0, 0), I(0, 1), I(0, 2), I(1, 1), I(1, 2), I(2, 2)};
    const double toro_order[6] = {I(0, 0), I(0, 1), I(1, 1), I(2, 2), I(0, 2), I(1, 2)};
    for (const double value : g2o ? g2o_order : toro_order) {
      out += ' ';
      AppendNumber(value, &out);
    }
    out += '\n';
  }
  return out;
}

bool SamePoseGraph(const PoseGraph& a, const PoseGraph& b) {
  if (a.has_initial_poses != b.has_initial_poses || a.vertices.size() != b.vertices.size() ||
      a.edges.size() != b.edges.size()) {
    return false;
  }
  const auto same_pose = [](const GraphPose& p, const GraphPose& q) {
    return p.x_m == q.x_m && p.y_m == q.y_m && p.yaw_rad == q.yaw_rad;
  };
  for (std::size_t i = 0; i < a.vertices.size(); ++i) {
    if (a.vertices[i].id != b.vertices[i].id || !same_pose(a.vertices[i].T_world_vertex, b.vertices[i].T_world_vertex)) {
      return false;
    }
  }
  for (std::size_t i = 0; i < a.edges.size(); ++i) {
    const GraphEdge& p = a.edges[i];
    const GraphEdge& q = b.edges[i];
    if (p.from != q.from || p.to != q.to || !same_pose(p.T_a_b, q.T_a_b) || p.information != q.information) return false;
  }
  return true;
}

}  // namespace adit::slam
