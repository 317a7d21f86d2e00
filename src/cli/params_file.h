// Loads the core's parameters: the defaults, overridden by a YAML file when one is named.
#pragma once

#include <string>

#include "base/error.h"
#include "core/core_params.h"

namespace adit::cli {

Outcome<CoreParams> LoadCoreParams(const std::string& path);  // empty path: the defaults

}  // namespace adit::cli
