// Import and frame-log throughput (issue 2), on the whole Intel Research Lab bag of
// ../shared/data (13,631 scans + 26,915 odometry = 40,546 frames):
//   BM_ImportIntelBag        ReadRosBag: file -> frames (targets: < 2 s on one core)
//   BM_WriteIntelFrameLog    FrameLogWriter: frames -> frame log file
//   BM_ReadIntelFrameLog     ReadFrameLogFile: frame log file -> frames (target: < 0.2 s)
//   BM_ReadIntelFrameLogNext FrameLogReader::Next over bytes already in memory
//   BM_ImportMitCsailClf     ReadCarmenFile on mit-csail.clf (1,988 scans of 361 beams)
// Each reports frames/s and bytes/s of the file it reads or writes. Without shared/data
// each benchmark stops with a message saying so.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "import/carmen_reader.h"
#include "io/file.h"
#include "io/frame_log_reader.h"
#include "io/frame_log_writer.h"
#include "rosbag/bag_reader.h"

namespace adit {
namespace {

const std::string kDataDir = std::string(ADIT_SOURCE_DIR) + "/../shared/data/carmen/inesctec_slam_benchmark/";
const std::string kIntelBag = kDataDir + "intel.orig.bag";

std::string FrameLogPath() { return (std::filesystem::temp_directory_path() / "adit_import_bench_intel.adit").string(); }

// The Intel bag imported once per process, for the frame-log benchmarks.
const ImportedLog* IntelLog() {
  static const std::unique_ptr<ImportedLog> log = [] {
    Outcome<ImportedLog> read = ReadRosBag(kIntelBag, {});
    return read.ok() ? std::make_unique<ImportedLog>(std::move(read).value()) : nullptr;
  }();
  return log.get();
}

bool WriteFrameLog(const ImportedLog& log, const std::string& path, std::string* why) {
  Outcome<std::unique_ptr<FrameLogWriter>> writer = FrameLogWriter::Create(path, log.sensors);
  if (!writer.ok()) {
    *why = writer.error().message;
    return false;
  }
  for (const Frame& frame : log.frames) {
    if (auto error = writer.value()->Append(frame)) {
      *why = error->message;
      return false;
    }
  }
  if (auto error = writer.value()->Close()) {
    *why = error->message;
    return false;
  }
  return true;
}

void Report(benchmark::State& state, std::size_t frames, std::uintmax_t bytes) {
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["frames"] = static_cast<double>(frames);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes));
}

void BM_ImportIntelBag(benchmark::State& state) {
  if (!std::filesystem::exists(kIntelBag)) return state.SkipWithError(("absent: " + kIntelBag).c_str());
  std::size_t frames = 0;
  for (auto _ : state) {
    Outcome<ImportedLog> log = ReadRosBag(kIntelBag, {});
    if (!log.ok()) return state.SkipWithError(log.error().message.c_str());
    frames = log.value().frames.size();
    benchmark::DoNotOptimize(log);
  }
  Report(state, frames, std::filesystem::file_size(kIntelBag));
}
BENCHMARK(BM_ImportIntelBag)->Unit(benchmark::kMillisecond);

void BM_WriteIntelFrameLog(benchmark::State& state) {
  const ImportedLog* log = IntelLog();
  if (log == nullptr) return state.SkipWithError(("cannot import " + kIntelBag).c_str());
  const std::string path = FrameLogPath();
  std::string why;
  for (auto _ : state) {
    if (!WriteFrameLog(*log, path, &why)) return state.SkipWithError(why.c_str());
  }
  Report(state, log->frames.size(), std::filesystem::file_size(path));
}
BENCHMARK(BM_WriteIntelFrameLog)->Unit(benchmark::kMillisecond);

void BM_ReadIntelFrameLog(benchmark::State& state) {
  const ImportedLog* log = IntelLog();
  if (log == nullptr) return state.SkipWithError(("cannot import " + kIntelBag).c_str());
  const std::string path = FrameLogPath();
  std::string why;
  if (!WriteFrameLog(*log, path, &why)) return state.SkipWithError(why.c_str());
  std::size_t frames = 0;
  for (auto _ : state) {
    Outcome<FrameLogContents> contents = ReadFrameLogFile(path);
    if (!contents.ok() || contents.value().error) return state.SkipWithError("the frame log does not read back");
    frames = contents.value().frames.size();
    benchmark::DoNotOptimize(contents);
  }
  Report(state, frames, std::filesystem::file_size(path));
}
BENCHMARK(BM_ReadIntelFrameLog)->Unit(benchmark::kMillisecond);

// The decoding alone: bytes already in memory, frames visited but not kept.
void BM_ReadIntelFrameLogNext(benchmark::State& state) {
  const ImportedLog* log = IntelLog();
  if (log == nullptr) return state.SkipWithError(("cannot import " + kIntelBag).c_str());
  const std::string path = FrameLogPath();
  std::string why;
  if (!WriteFrameLog(*log, path, &why)) return state.SkipWithError(why.c_str());
  const std::string bytes = ReadFile(path).value();
  std::size_t frames = 0;
  for (auto _ : state) {
    state.PauseTiming();  // Open takes the bytes by value: the copy is not the reader's work
    std::string copy = bytes;
    state.ResumeTiming();
    Outcome<FrameLogReader> reader = FrameLogReader::Open(std::move(copy), path);
    if (!reader.ok()) return state.SkipWithError(reader.error().message.c_str());
    Frame frame;
    frames = 0;
    while (reader.value().Next(&frame)) ++frames;
    benchmark::DoNotOptimize(frame);
  }
  Report(state, frames, bytes.size());
}
BENCHMARK(BM_ReadIntelFrameLogNext)->Unit(benchmark::kMillisecond);

void BM_ImportMitCsailClf(benchmark::State& state) {
  const std::string path = kDataDir + "mit-csail.clf";
  if (!std::filesystem::exists(path)) return state.SkipWithError(("absent: " + path).c_str());
  std::size_t frames = 0;
  for (auto _ : state) {
    Outcome<ImportedLog> log = ReadCarmenFile(path);
    if (!log.ok()) return state.SkipWithError(log.error().message.c_str());
    frames = log.value().frames.size();
    benchmark::DoNotOptimize(log);
  }
  Report(state, frames, std::filesystem::file_size(path));
}
BENCHMARK(BM_ImportMitCsailClf)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace adit
