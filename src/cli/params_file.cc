#include "cli/params_file.h"

#include "io/file.h"
#include "io/params_yaml.h"

namespace adit::cli {

Outcome<CoreParams> LoadCoreParams(const std::string& path) {
  if (path.empty()) return CoreParams{};
  Outcome<std::string> text = ReadFile(path);
  if (!text.ok()) return text.error();
  return ParseCoreParams(text.value(), path);
}

ParamGroup DescribeMapParams(MapParams& params) {
  ParamGroup root = DescribeParams(params.core, "core");
  ParamGroup refinement = DescribeParams(params.refinement, "scan_refinement");
  refinement.doc = "adit map only: the scan-level refinement after SLAM (slam/scan_refinement.h)";
  refinement.fields.insert(refinement.fields.begin(),
                           {"enabled", ParamType::kBool, &params.refine_scans, "",
                            "refine the key scans' poses with cross-pass scan matches (--no-refine-scans: off)"});
  root.groups.push_back(std::move(refinement));
  return root;
}

Outcome<MapParams> LoadMapParams(const std::string& path) {
  MapParams params;
  if (path.empty()) return params;
  Outcome<std::string> text = ReadFile(path);
  if (!text.ok()) return text.error();
  if (Status status = ReadParamsYaml(text.value(), path, DescribeMapParams(params))) return *status;
  std::string why;
  if (!params.core.IsValid(&why)) return Error{path + ": invalid: " + why};
  if (!params.refinement.IsValid(&why)) return Error{path + ": invalid: " + why};
  return params;
}

}  // namespace adit::cli
