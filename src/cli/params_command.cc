// `adit params print [--params FILE]`.
#include <cstdio>

#include "cli/commands.h"
#include "cli/params_file.h"
#include "io/params_yaml.h"

namespace adit::cli {

int RunParamsPrint(const std::string& params_path) {
  Outcome<CoreParams> params = LoadCoreParams(params_path);
  if (!params.ok()) {
    std::fprintf(stderr, "adit: %s\n", params.error().message.c_str());
    return 1;
  }
  std::fputs(PrintParamsYaml(DescribeParams(params.value(), "core")).c_str(), stdout);
  return 0;
}

}  // namespace adit::cli
