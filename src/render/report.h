// The mission report (issue 6 item 5): report.md next to a run's or a map's products, for a
// person to read -- the trajectory on the map, the state timeline, methane against distance,
// where and why the robot was blocked, 3-D views, and the SHA-256 of every product file.
//
// Two levels:
//   BuildReport     pure: pieces in, files out (report.md and its pictures, as bytes).
//   WriteMissionReport  the one call for `adit run` / `adit map`: reads the trace, the
//                   trajectory, the map and any PLY from the output folder, builds the
//                   report, writes its pictures, hashes every file in the folder (sorted by
//                   name, report.md itself excepted) and writes report.md last.
// Everything in the report is a function of the files (no clock, no absolute path), so
// the same run gives the same report bytes -- except the 3-D view, which is an OSMesa
// picture (docs/render.md), and whose hash therefore may differ between machines.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "base/error.h"
#include "io/map_writers.h"
#include "render/trace_digest.h"

namespace adit::render {

struct ReportPicture {
  std::string file;     // relative to the report's folder
  std::string caption;
};

struct ProductFile {
  std::string name;     // relative to the report's folder
  std::int64_t bytes = 0;
  std::string sha256;   // 64 hex digits
};

struct ReportInputs {
  std::string title;                         // "adit run gas_pocket, seed 1"
  std::optional<TraceDigest> trace;          // none for `adit map`
  std::vector<StampedPose> trajectory;       // drawn on the map; empty: the trace's poses
  std::string trajectory_label = "estimate"; // "truth" for a simulated run
  std::optional<GridImage> map;              // the occupancy grid to draw on; none: a blank frame
  std::vector<double> gas_levels_pct = {1.0, 1.5};  // dashed lines: warning, retreat
  std::vector<ReportPicture> pictures;       // pictures already in the folder (3-D views)
  std::vector<ProductFile> products;
};

struct ReportFiles {
  std::vector<std::pair<std::string, std::string>> pictures;  // name, PNG bytes
  std::string markdown;                                        // report.md
};

// Errors only when a picture cannot be encoded; missing pieces are left out of the report
// with a sentence saying so.
Outcome<ReportFiles> BuildReport(const ReportInputs& inputs);

struct ReportRequest {
  std::string out_dir;                     // the run's or map's folder; report.md goes here
  std::string title;
  std::string trace_file;                  // names relative to out_dir; "" when there is none
  std::string trajectory_file;             // TUM
  std::string trajectory_label = "estimate";
  std::string map_pgm;                     // with map_yaml for resolution and origin
  std::string map_yaml;
  std::vector<std::string> ply_files;      // each drawn as a 3-D view ("iso")
  int view_width_px = 1280;
  int view_height_px = 720;
};

// The request for a folder from the files it holds: trace.jsonl; truth.tum (label "truth")
// or else trajectory.tum (label "estimate"); map.pgm with map.yaml; every *.ply in it (not
// in subfolders), sorted. Title: the folder's name. Callers override what they know better.
ReportRequest FindReportInputs(const std::string& dir);

// Writes report.md (and report_*.png) into request.out_dir. Errors name the file that could
// not be read or written; a 3-D view OSMesa cannot draw is a sentence in the report instead.
Status WriteMissionReport(const ReportRequest& request);

// The product files of a folder: every regular file under it, recursively, sorted by name,
// with size and SHA-256; `skip` names (relative) are left out.
Outcome<std::vector<ProductFile>> HashFolder(const std::string& dir, const std::vector<std::string>& skip);

}  // namespace adit::render
