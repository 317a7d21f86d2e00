// Compares PNG bytes with a committed golden picture under golden/render/. With
// ADIT_UPDATE_GOLDEN=1 in the environment the picture is rewritten instead (review it, and
// say why in the commit): the single command is in docs/render.md.
#pragma once

#include <cstdlib>
#include <string>

#include "io/file.h"

namespace adit::render::testing {

inline std::string GoldenPath(const std::string& name) { return std::string(ADIT_SOURCE_DIR) + "/golden/render/" + name; }

// "" when the bytes match the golden file (or it was rewritten), else why not.
inline std::string CompareGolden(const std::string& name, const std::string& bytes) {
  const char* update = std::getenv("ADIT_UPDATE_GOLDEN");
  if (update != nullptr && std::string(update) == "1") {
    if (Status s = WriteFileAtomic(GoldenPath(name), bytes)) return s->message;
    return "";
  }
  Outcome<std::string> golden = ReadFile(GoldenPath(name));
  if (!golden.ok()) return golden.error().message;
  if (golden.value() != bytes) {
    return name + ": " + std::to_string(bytes.size()) + " bytes differ from the golden " +
           std::to_string(golden.value().size()) + " bytes (ADIT_UPDATE_GOLDEN=1 rewrites it)";
  }
  return "";
}

}  // namespace adit::render::testing
