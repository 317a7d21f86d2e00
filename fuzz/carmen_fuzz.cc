// libFuzzer target for the CARMEN importer (import/carmen_reader.h). Bytes go through
// ParseCarmen (and, when they start with the gzip magic, through Gunzip first). Invariants,
// not just "no crash":
//   - an Error's message is "fuzz.clf:LINE: ..." with 1 <= LINE <= the number of lines;
//   - otherwise the sensor table is valid, every frame passes CheckFrame, the stream passes
//     TimeOrderCheck and is sorted by time as a whole, and the counts in stats add up.
// Run: ./fuzz/carmen_fuzz -max_total_time=60 fuzz/corpus/carmen (docs/import.md).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "text_error_checks.h"
#include "import/carmen_reader.h"
#include "import/gzip.h"
#include "io/frame_validate.h"

namespace {

constexpr const char* kName = "fuzz.clf";

[[noreturn]] void Fail(const std::string& why) { adit::fuzz::Fail("carmen_fuzz", why); }

using adit::fuzz::CountLines;

void CheckError(const adit::Error& error, std::string_view text) {
  adit::fuzz::CheckLineError("carmen_fuzz", kName, error, text);
}

void CheckLog(const adit::ImportedLog& log, std::string_view text) {
  if (auto why = adit::CheckSensorTable(log.sensors)) Fail("sensor table: " + *why);
  adit::TimeOrderCheck order;
  adit::TimeUs previous_us = 0;
  for (const adit::Frame& frame : log.frames) {
    if (auto why = adit::CheckFrame(frame, log.sensors)) Fail("frame: " + *why);
    if (auto why = order.Accept(frame)) Fail("time order: " + *why);
    if (frame.time_us < previous_us) Fail("stream not sorted by time");
    previous_us = frame.time_us;
  }
  if (log.stats.scans + log.stats.odometry != static_cast<std::int64_t>(log.frames.size())) Fail("frame counts");
  if (log.stats.lines != CountLines(text)) Fail("line count");
  if (log.stats.time_repairs < 0 || log.stats.time_repairs > static_cast<std::int64_t>(log.frames.size())) {
    Fail("repair count");
  }
}

void ParseAndCheck(std::string_view text) {
  const adit::Outcome<adit::ImportedLog> log = adit::ParseCarmen(text, kName);
  if (log.ok()) {
    CheckLog(log.value(), text);
  } else {
    CheckError(log.error(), text);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  if (adit::IsGzip(bytes)) {
    const adit::Outcome<std::string> text = adit::Gunzip(bytes, kName);
    if (text.ok()) {
      ParseAndCheck(text.value());
    } else if (text.error().message.rfind(std::string(kName) + ": gzip: ", 0) != 0) {
      Fail("gzip error without the name: " + text.error().message);
    }
    return 0;
  }
  ParseAndCheck(bytes);
  return 0;
}
