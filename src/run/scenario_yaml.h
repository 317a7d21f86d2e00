// The strict reader of scenario files (docs/scenarios.md). Strict as io/params_yaml.h:
//   - an unknown key is "FILE:LINE: unknown key 'a.b' (known: ...)";
//   - a value of the wrong type or out of range is "FILE:LINE: a.b: why";
//   - a missing required key is "FILE:LINE: a: missing key 'b'";
//   - a world that is not closed or an image that cannot be read is the simulator's message
//     ("FILE: world is not closed: ...", "IMAGE: pixel (x, y): ...") after the scenario file.
// Keys left out keep the defaults of run/scenario.h and the sim/ params structs. The
// `core:` block is the core's parameter tree (core/core_params.h), read by ParseCoreParams
// with the scenario file's line numbers.
#pragma once

#include <string>

#include "base/error.h"
#include "run/scenario.h"

namespace adit::run {

// Reads a scenario from `text`. `file_name` prefixes every message and is the folder that
// a floor plan's relative path is resolved against; the scenario's name is its stem.
Outcome<Scenario> ParseScenario(const std::string& text, const std::string& file_name);

// Reads the file, then ParseScenario; also proves the world builds (BuildScenarioWorld),
// so a scenario that loads is one that runs.
Outcome<Scenario> LoadScenario(const std::string& path);

}  // namespace adit::run
