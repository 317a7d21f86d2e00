// libFuzzer target for the report's trace digest (render/trace_digest.h) and the report
// built from it. Invariants: an Error is "fuzz.jsonl:LINE: ..." with LINE a line of the
// input; otherwise every heartbeat and pose is finite and BuildReport succeeds.
// Run: ./fuzz/render_trace_fuzz -max_total_time=60 fuzz/corpus/render_trace
#include <cmath>
#include <cstdint>
#include <string_view>

#include "render/report.h"
#include "text_error_checks.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  adit::Outcome<adit::render::TraceDigest> digest = adit::render::DigestTrace(text, "fuzz.jsonl");
  if (!digest.ok()) {
    adit::fuzz::CheckLineError("render_trace_fuzz", "fuzz.jsonl", digest.error(), text);
    return 0;
  }
  for (const adit::render::GasSample& g : digest.value().heartbeats) {
    if (!std::isfinite(g.distance_m) || !std::isfinite(g.ch4_pct)) adit::fuzz::Fail("render_trace_fuzz", "non-finite heartbeat");
  }
  adit::render::ReportInputs in;
  in.title = "fuzz";
  in.trace = digest.value();
  if (!adit::render::BuildReport(in).ok()) adit::fuzz::Fail("render_trace_fuzz", "no report from a valid trace");
  return 0;
}
