// `adit params print [--params FILE] [--map]`.
#include <cstdio>

#include "cli/commands.h"
#include "cli/params_file.h"
#include "io/params_yaml.h"

namespace adit::cli {

int RunParamsPrint(const std::string& params_path, bool map) {
  if (map) {
    Outcome<MapParams> params = LoadMapParams(params_path);
    if (!params.ok()) {
      std::fprintf(stderr, "adit: %s\n", params.error().message.c_str());
      return 1;
    }
    std::fputs(PrintParamsYaml(DescribeMapParams(params.value())).c_str(), stdout);
    return 0;
  }
  Outcome<CoreParams> params = LoadCoreParams(params_path);
  if (!params.ok()) {
    std::fprintf(stderr, "adit: %s\n", params.error().message.c_str());
    return 1;
  }
  std::fputs(PrintParamsYaml(DescribeParams(params.value(), "core")).c_str(), stdout);
  return 0;
}

}  // namespace adit::cli
