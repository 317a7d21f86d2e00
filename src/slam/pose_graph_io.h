// g2o and TORO (HOG-Man) text for 2-D pose graphs: read strictly, write canonically.
//
// Records (one per line, fields separated by spaces or tabs; blank lines and lines that
// start with '#', such as TORO's #LOOP / #SEQUENTIAL markers, are skipped):
//   VERTEX_SE2 id x y yaw                           (g2o)
//   EDGE_SE2   a b dx dy dyaw I11 I12 I13 I22 I23 I33 (g2o: upper triangle, row-major)
//   VERTEX2    id x y yaw                           (TORO)
//   EDGE2      a b dx dy dyaw ff fs ss rr fr sr      (TORO: I11 I12 I22 I33 I13 I23)
// Quirks of real files (../shared/data/SOURCES.md) and what the reader does:
//   - three-digit exponents (1.071885e+001): accepted (std::from_chars);
//   - denormal information entries (FRH: 6.95335e-310): any subnormal number reads as 0;
//   - no VERTEX lines at all (SE-Sync manhattan, CSAIL, kitti): vertices are the ids the edges
//     name, sorted, at the origin, and has_initial_poses is false;
//   - some VERTEX lines but an edge names a vertex without one: rejected;
//   - self-loop edges (a == b, NewCollege): rejected — they carry no relative information;
//   - loop edges with a > b: accepted as they are;
//   - a non-finite number, a duplicate vertex id, a non-positive-definite information matrix,
//     a missing or extra field, an unknown record: rejected.
// Every rejection is an Error "NAME:LINE: why" (LINE counts from 1).
#pragma once

#include <string>
#include <string_view>

#include "base/error.h"
#include "slam/pose_graph.h"

namespace adit::slam {

enum class GraphFormat { kG2o, kToro };

// Parses `text`; `name` is only used in error messages (a path, or "fuzz.g2o").
Outcome<PoseGraph> ParsePoseGraph(std::string_view text, const std::string& name);
// Reads and parses a file.
Outcome<PoseGraph> ReadPoseGraph(const std::string& path);

// The graph as text: vertices first (only when has_initial_poses), then edges, in order,
// numbers in shortest round-trip form. ParsePoseGraph(WritePoseGraph(g)) == g exactly.
std::string WritePoseGraph(const PoseGraph& graph, GraphFormat format);

// True when the two graphs are identical value by value (ids, poses, edges, information).
bool SamePoseGraph(const PoseGraph& a, const PoseGraph& b);

}  // namespace adit::slam
