#include "cli/params_file.h"

#include "io/file.h"

namespace adit::cli {

Outcome<CoreParams> LoadCoreParams(const std::string& path) {
  if (path.empty()) return CoreParams{};
  Outcome<std::string> text = ReadFile(path);
  if (!text.ok()) return text.error();
  return ParseCoreParams(text.value(), path);
}

}  // namespace adit::cli
