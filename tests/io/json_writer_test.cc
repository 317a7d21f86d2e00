// Canonical numbers and strings of the trace: shortest round-trip, -0 folded, escapes;
// and the trace's per-step line order with command de-duplication.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <string>

#include "io/json_writer.h"
#include "io/trace_writer.h"

namespace adit {

TEST_CASE("numbers print in the shortest form that reads back exactly") {
  for (double v : {0.1, 1.0 / 3.0, 1e-300, 123456789.125, -2.5, 5e-324, 1.7976931348623157e308}) {
    std::string text;
    AppendJsonNumber(v, &text);
    CHECK(std::strtod(text.c_str(), nullptr) == v);
  }
  std::string text;
  AppendJsonNumber(0.1, &text);
  CHECK(text == "0.1");
  text.clear();
  AppendJsonNumber(-0.0, &text);
  CHECK(text == "0");
  text.clear();
  AppendJsonNumber(2.0, &text);
  CHECK(text == "2");
}

TEST_CASE("strings are escaped per RFC 8259") {
  std::string text;
  AppendJsonString("a\"b\\c\nd\x01", &text);
  CHECK(text == "\"a\\\"b\\\\c\\nd\\u0001\"");
}

TEST_CASE("json lines keep the order fields are added") {
  CHECK(JsonLine().Int("t_us", 5).Str("type", "x").Bool("stop", true).Num("v", 0.5).Finish() ==
        "{\"t_us\":5,\"type\":\"x\",\"stop\":true,\"v\":0.5}\n");
}

TEST_CASE("the trace writes changes, events, then the command only when it changes") {
  TraceWriter writer;
  std::string out;
  StepOutput step;
  step.time_us = 10;
  step.frame_index = 0;
  step.changes.push_back({MissionState::kIdle, MissionState::kExplore, "operator start"});
  step.events.push_back({"methane_warning", "methane 1.00 % >= 1.00 %"});
  writer.Append(step, &out);
  CHECK(out ==
        "{\"t_us\":10,\"frame\":0,\"type\":\"state\",\"from\":\"idle\",\"to\":\"explore\",\"reason\":\"operator start\"}\n"
        "{\"t_us\":10,\"frame\":0,\"type\":\"event\",\"name\":\"methane_warning\",\"detail\":\"methane 1.00 % >= 1.00 %\"}\n"
        "{\"t_us\":10,\"frame\":0,\"type\":\"command\",\"speed_mps\":0,\"curvature_inv_m\":0,\"tilt_scan_request\":false,\"stop\":true}\n");
  out.clear();
  StepOutput same;
  same.time_us = 20;
  same.frame_index = 1;
  writer.Append(same, &out);
  CHECK(out.empty());
  same.command.speed_mps = 0.25;
  same.command.stop = false;
  writer.Append(same, &out);
  CHECK(out == "{\"t_us\":20,\"frame\":1,\"type\":\"command\",\"speed_mps\":0.25,\"curvature_inv_m\":0,\"tilt_scan_request\":false,\"stop\":false}\n");
}

}  // namespace adit
