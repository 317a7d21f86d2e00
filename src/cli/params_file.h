// Loads parameters from a YAML file: the core's (`adit replay`, `adit params print`), or adit
// map's, which are the core's tree plus a `scan_refinement` group. The defaults, overridden by
// the file when one is named. Strict (io/params_yaml.h): an unknown key is FILE:LINE: key.
#pragma once

#include <string>

#include "base/error.h"
#include "base/params.h"
#include "core/core_params.h"
#include "slam/scan_refinement.h"

namespace adit::cli {

Outcome<CoreParams> LoadCoreParams(const std::string& path);  // empty path: the defaults

// `adit map`'s parameters. The refinement runs outside the core (after Slam2d::Finish), so its
// params are not the core's; one file still carries both, so a mapping set-up is one file.
struct MapParams {
  CoreParams core;
  // The scan-level refinement after SLAM, on by default: on every benchmark log it measured
  // better or equal (docs/results.md, session 12), for ~20 % more CPU.
  bool refine_scans = true;
  slam::ScanRefinementParams refinement;
};

// The tree: the core's groups, then `scan_refinement` ({enabled, the refinement's fields}).
// The references stay valid while `params` lives.
ParamGroup DescribeMapParams(MapParams& params);
Outcome<MapParams> LoadMapParams(const std::string& path);  // empty path: the defaults

}  // namespace adit::cli
