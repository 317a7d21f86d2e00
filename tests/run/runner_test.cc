// The runner end to end on fixtures/run/tiny.yaml: the same seed gives the same bytes in
// every file of the run; another seed gives another frame log; the recorded frame log,
// replayed through a fresh core with the recorded params.yaml (what `adit replay` does),
// reproduces trace.jsonl byte for byte; the summary lists every expectation.
#include <catch2/catch.hpp>

#include <string>

#include "core/core.h"
#include "io/file.h"
#include "io/frame_log_reader.h"
#include "io/trace_writer.h"
#include "run/runner.h"
#include "run/scenario_yaml.h"

namespace adit::run {
namespace {

const std::string kTiny = std::string(ADIT_SOURCE_DIR) + "/fixtures/run/tiny.yaml";
const char* kFiles[] = {kFramesFile, kTraceFile, kTruthFile, kSummaryFile, kParamsFile};

RunResult RunInto(const std::string& dir, std::uint64_t seed) {
  Outcome<Scenario> s = LoadScenario(kTiny);
  REQUIRE(s.ok());
  Outcome<sim::World> world = BuildScenarioWorld(s.value());
  REQUIRE(world.ok());
  std::system(("rm -rf " + dir).c_str());
  RunOptions options;
  options.out_dir = dir;
  options.seed = seed;
  Outcome<RunResult> r = RunScenario(s.value(), world.value(), options);
  REQUIRE(r.ok());
  return r.value();
}

std::string Read(const std::string& path) {
  Outcome<std::string> text = ReadFile(path);
  REQUIRE(text.ok());
  return text.value();
}

TEST_CASE("the same seed gives the same bytes; another seed other frames") {
  const RunResult a = RunInto("/tmp/adit_runner_test_a", 1);
  RunInto("/tmp/adit_runner_test_b", 1);
  for (const char* f : kFiles) {
    INFO(f);
    CHECK(Read(std::string("/tmp/adit_runner_test_a/") + f) == Read(std::string("/tmp/adit_runner_test_b/") + f));
  }
  RunInto("/tmp/adit_runner_test_c", 2);
  CHECK(Read("/tmp/adit_runner_test_a/frames.adit") != Read("/tmp/adit_runner_test_c/frames.adit"));
  CHECK(a.facts.outcome == "exited");
  CHECK_FALSE(a.facts.collided);
  REQUIRE(a.expectations.size() == 3);
}

TEST_CASE("replaying the recorded frames with the recorded params reproduces the trace") {
  RunInto("/tmp/adit_runner_test_r", 1);
  Outcome<CoreParams> params = ParseCoreParams(Read("/tmp/adit_runner_test_r/params.yaml"), "params.yaml");
  REQUIRE(params.ok());
  Outcome<FrameLogReader> reader = FrameLogReader::Open(Read("/tmp/adit_runner_test_r/frames.adit"), "frames.adit");
  REQUIRE(reader.ok());
  Core core(params.value(), reader.value().sensors());
  TraceWriter trace;
  std::string replayed;
  Frame frame;
  while (reader.value().Next(&frame)) trace.Append(core.Step(frame), &replayed);
  CHECK_FALSE(reader.value().error());
  CHECK(replayed == Read("/tmp/adit_runner_test_r/trace.jsonl"));
}

TEST_CASE("the summary names every expectation with its verdict") {
  RunInto("/tmp/adit_runner_test_s", 1);
  const std::string summary = Read("/tmp/adit_runner_test_s/summary.json");
  CHECK(summary.rfind("{\"scenario\":\"tiny\",\"seed\":1,\"outcome\":\"exited\",\"final_state\":\"exited\"", 0) == 0);
  for (const char* id : {"no_collision", "exit_at_start", "scans"}) {
    CHECK(summary.find(std::string("{\"id\":\"") + id + "\"") != std::string::npos);
  }
  CHECK(summary.find("\"expectations_passed\":3,\"expectations_failed\":0") != std::string::npos);
}

}  // namespace
}  // namespace adit::run
