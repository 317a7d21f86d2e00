// Whole-file reading and writing with errors that name the file.
#pragma once

#include <string>

#include "base/error.h"

namespace adit {

Outcome<std::string> ReadFile(const std::string& path);
// Writes to path.tmp then renames, so a reader never sees half a file.
Status WriteFileAtomic(const std::string& path, const std::string& contents);

}  // namespace adit
