// What the mission report needs from a run's trace (io/trace_writer.h, docs/formats.md):
// the state changes with their reasons, the events, the heartbeats' distance and methane,
// and the pose estimates. A reader for the flat JSON lines TraceWriter writes (one object
// per line, string and number values, no nesting): lines of other types are skipped, and a
// malformed line is an error naming its line number.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "base/error.h"
#include "base/time.h"
#include "io/map_writers.h"

namespace adit::render {

struct TraceStateChange {
  TimeUs t_us = 0;
  std::string from, to, reason;
};

struct TraceEvent {
  TimeUs t_us = 0;
  std::string name, detail;
};

struct GasSample {
  TimeUs t_us = 0;
  double distance_m = 0.0;
  double ch4_pct = 0.0;
};

struct TraceDigest {
  std::vector<TraceStateChange> changes;
  std::vector<TraceEvent> events;
  std::vector<GasSample> heartbeats;
  std::vector<StampedPose> poses;  // the core's estimate, when it had one
  TimeUs end_us = 0;               // the last line's time
  std::int64_t lines = 0;
};

Outcome<TraceDigest> DigestTrace(std::string_view trace_jsonl, const std::string& name);

// The raw value of `key` in one flat JSON object line: a string's contents unescaped, or a
// number's text; false when the key is absent or the value malformed.
bool JsonFieldOf(std::string_view line, std::string_view key, std::string* value);

}  // namespace adit::render
