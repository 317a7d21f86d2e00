// Fuzz target: bytes as a params YAML file. Invariants beyond "no crash":
//  - either an error whose message starts with the file name, or parameters that are valid;
//  - valid parameters print to a text that parses back to the very same print (the
//    printer and the strict reader agree on every value, including odd doubles).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "core/core_params.h"
#include "io/params_yaml.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace adit;
  if (size > 4096) return 0;
  const std::string text(reinterpret_cast<const char*>(data), size);
  auto params = ParseCoreParams(text, "fuzz.yaml");
  if (!params.ok()) {
    if (params.error().message.rfind("fuzz.yaml", 0) != 0) std::abort();
    return 0;
  }
  std::string why;
  if (!params.value().IsValid(&why)) std::abort();
  const std::string printed = PrintParamsYaml(DescribeParams(params.value(), "core"));
  auto again = ParseCoreParams(printed, "printed.yaml");
  if (!again.ok()) std::abort();
  if (PrintParamsYaml(DescribeParams(again.value(), "core")) != printed) std::abort();
  return 0;
}
