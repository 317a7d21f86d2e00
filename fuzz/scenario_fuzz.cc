// Fuzz target for the scenario reader (run/scenario_yaml.h). Invariant: a text either
// reads into a scenario whose parts validate (the sim params and fault plan IsValid, the
// core params IsValid, every expectation has an id), or the error names the file
// ("fuzz.yaml:LINE: ..." or "fuzz.yaml: ..."). Worlds are not built: that is World::Build's
// own fuzzing, and a floor plan would read files.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "run/scenario_yaml.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  adit::Outcome<adit::run::Scenario> s = adit::run::ParseScenario(text, "fuzz.yaml");
  if (!s.ok()) {
    if (s.error().message.rfind("fuzz.yaml", 0) != 0) std::abort();
    return 0;
  }
  const adit::run::Scenario& v = s.value();
  std::string why;
  if (!v.core.IsValid(&why) || !v.faults.IsValid(&why) || !v.vehicle.IsValid(&why)) std::abort();
  if (!v.horizontal.laser.IsValid(&why) || !v.tilt.tilt.IsValid(&why) || !v.odometry.IsValid(&why)) std::abort();
  if (!v.gas.sensor.IsValid(&why) || v.time_limit_us <= 0) std::abort();
  for (const adit::run::Expectation& x : v.expectations) {
    if (x.id.empty()) std::abort();
  }
  return 0;
}
