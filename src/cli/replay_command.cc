// `adit replay LOG --out DIR`: runs a frame log through the core and writes
// DIR/trace.jsonl (the output trace, docs/formats.md) and DIR/summary.json. Progress and
// wall-clock speed go to stderr only, never into DIR, so DIR's bytes depend on the frames
// and the parameters alone.
#include <sys/stat.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <map>
#include <optional>
#include <string>

#include "cli/commands.h"
#include "cli/params_file.h"
#include "core/core.h"
#include "io/file.h"
#include "io/frame_log_reader.h"
#include "io/json_writer.h"
#include "io/trace_writer.h"

namespace adit::cli {
namespace {

struct ReplayTally {
  std::int64_t frames = 0;
  std::int64_t changes = 0;
  std::map<std::string, std::int64_t> events;  // by name, printed in name order
  TimeUs first_us = 0;
  TimeUs last_us = 0;
  MissionState state = MissionState::kIdle;
  std::string last_reason;
};

std::string SummaryJson(const ReplayTally& tally, const FrameLogReader& reader, const std::string& log_name) {
  std::string events = "{";
  for (const auto& [name, count] : tally.events) {
    if (events.size() > 1) events += ",";
    AppendJsonString(name, &events);
    events += ":" + std::to_string(count);
  }
  events += "}";
  return JsonLine()
      .Str("log", log_name)
      .Int("frames_stepped", tally.frames)
      .Int("frames_in_log", reader.records_read())
      .Int("bytes_dropped", static_cast<std::int64_t>(reader.bytes_dropped()))
      .Str("log_problem", reader.error() ? reader.error()->message : "")
      .Int("first_t_us", tally.first_us)
      .Int("last_t_us", tally.last_us)
      .Str("final_state", MissionStateName(tally.state))
      .Str("last_change_reason", tally.last_reason)
      .Int("state_changes", tally.changes)
      .Raw("events", events)
      .Finish();
}

void Tally(const StepOutput& out, ReplayTally* tally) {
  if (tally->frames == 0) tally->first_us = out.time_us;
  ++tally->frames;
  tally->last_us = out.time_us;
  tally->state = out.state;
  tally->changes += static_cast<std::int64_t>(out.changes.size());
  if (!out.changes.empty()) tally->last_reason = out.changes.back().reason;
  for (const Event& e : out.events) ++tally->events[e.name];
}

class Progress {
 public:
  Progress(std::size_t total_bytes, bool quiet) : total_bytes_(total_bytes), quiet_(quiet) {}
  void Update(std::int64_t frames, std::size_t bytes_done, const StepOutput& out) {
    if (quiet_ || total_bytes_ == 0) return;
    if (!started_) {
      started_ = true;
      first_us_ = out.time_us;
    }
    const int percent = static_cast<int>(100.0 * static_cast<double>(bytes_done) / static_cast<double>(total_bytes_));
    if (percent < next_percent_) return;
    next_percent_ = percent + 10;
    std::fprintf(stderr, "\rreplay: %3d %%  %lld frames  %.1f s into the log  state %-8s", percent,
                 static_cast<long long>(frames), UsToSeconds(out.time_us - first_us_), MissionStateName(out.state));
    std::fflush(stderr);
  }
  void Done() {
    if (!quiet_) std::fprintf(stderr, "\n");
  }

 private:
  std::size_t total_bytes_;
  bool quiet_;
  int next_percent_ = 0;
  TimeUs first_us_ = 0;
  bool started_ = false;
};

}  // namespace

int RunReplay(const ReplayArgs& args) {
  Outcome<CoreParams> params = LoadCoreParams(args.params_path);
  if (!params.ok()) {
    std::fprintf(stderr, "adit: %s\n", params.error().message.c_str());
    return 1;
  }
  Outcome<std::string> bytes = ReadFile(args.log);
  if (!bytes.ok()) {
    std::fprintf(stderr, "adit: %s\n", bytes.error().message.c_str());
    return 2;
  }
  Outcome<FrameLogReader> opened = FrameLogReader::Open(std::move(bytes).value(), args.log);
  if (!opened.ok()) {
    std::fprintf(stderr, "adit: %s\n", opened.error().message.c_str());
    return 1;
  }
  FrameLogReader& reader = opened.value();
  if (::mkdir(args.out_dir.c_str(), 0755) != 0 && errno != EEXIST) {
    std::fprintf(stderr, "adit: %s: cannot create: %s\n", args.out_dir.c_str(), std::strerror(errno));
    return 2;
  }
  const std::string trace_path = args.out_dir + "/trace.jsonl";
  std::FILE* trace_file = std::fopen(trace_path.c_str(), "wb");
  if (trace_file == nullptr) {
    std::fprintf(stderr, "adit: %s: cannot create: %s\n", trace_path.c_str(), std::strerror(errno));
    return 2;
  }

  const auto wall_start = std::chrono::steady_clock::now();
  Core core(params.value(), reader.sensors());
  TraceWriter trace;
  ReplayTally tally;
  Progress progress(reader.size_bytes(), args.quiet);
  std::string lines;
  Frame frame;
  bool first = true;
  while (reader.Next(&frame)) {
    if (first && args.start) {
      const StepOutput out = core.Step(Frame{frame.time_us, OperatorCommand{OperatorAction::kStart}});
      trace.Append(out, &lines);
      Tally(out, &tally);
    }
    first = false;
    const StepOutput out = core.Step(frame);
    trace.Append(out, &lines);
    Tally(out, &tally);
    if (lines.size() > (1u << 16)) {  // write as we go: a crash keeps what was traced
      std::fwrite(lines.data(), 1, lines.size(), trace_file);
      lines.clear();
    }
    progress.Update(tally.frames, reader.bytes_consumed(), out);
  }
  progress.Done();
  std::fwrite(lines.data(), 1, lines.size(), trace_file);
  if (std::fclose(trace_file) != 0) {
    std::fprintf(stderr, "adit: %s: write failed\n", trace_path.c_str());
    return 2;
  }
  if (reader.error()) {
    std::fprintf(stderr, "adit: %s\nadit: replayed the %lld frames before it; dropped %zu bytes\n",
                 reader.error()->message.c_str(), static_cast<long long>(reader.records_read()), reader.bytes_dropped());
  }
  const std::string summary = SummaryJson(tally, reader, args.log);
  if (Status status = WriteFileAtomic(args.out_dir + "/summary.json", summary)) {
    std::fprintf(stderr, "adit: %s\n", status->message.c_str());
    return 2;
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  const double log_s = UsToSeconds(tally.last_us - tally.first_us);
  std::printf("replay: %lld frames, %.1f s of log in %.2f s wall (%.0fx real time); final state %s; "
              "%lld state changes; trace %s\n",
              static_cast<long long>(tally.frames), log_s, wall_s, wall_s > 0 ? log_s / wall_s : 0.0,
              MissionStateName(tally.state), static_cast<long long>(tally.changes), trace_path.c_str());
  for (const auto& [name, count] : tally.events) std::printf("  event %s x %lld\n", name.c_str(), static_cast<long long>(count));
  return reader.error() ? 1 : 0;
}

}  // namespace adit::cli
