// The mission report: the trace digest (state changes, events, heartbeats, poses; malformed
// lines are errors with their line number) and the report built from it -- the summary,
// the timeline, where and why blocked with the position at that time, the methane peak,
// every product with its SHA-256 -- the same bytes twice, and WriteMissionReport on a
// folder writing report.md and its pictures and hashing the files it found.
#include <catch2/catch.hpp>
#include <filesystem>

#include "io/file.h"
#include "render/report.h"
#include "render/sha256.h"

namespace adit::render {
namespace {

const char* kTrace =
    "{\"t_us\":0,\"frame\":0,\"type\":\"state\",\"from\":\"idle\",\"to\":\"explore\",\"reason\":\"operator start\"}\n"
    "{\"t_us\":0,\"frame\":0,\"type\":\"heartbeat\",\"state\":\"explore\",\"distance_m\":0,\"ch4_pct\":0,\"frames\":1}\n"
    "{\"t_us\":1000000,\"frame\":9,\"type\":\"command\",\"speed_mps\":0.5,\"curvature_inv_m\":0,\"tilt_scan_request\":false,\"stop\":false}\n"
    "{\"t_us\":10000000,\"frame\":90,\"type\":\"heartbeat\",\"state\":\"explore\",\"distance_m\":5,\"ch4_pct\":1.03,\"frames\":91}\n"
    "{\"t_us\":12000000,\"frame\":99,\"type\":\"event\",\"name\":\"methane_warning\",\"detail\":\"methane 1.03 % >= 1.00 %\"}\n"
    "{\"t_us\":20000000,\"frame\":180,\"type\":\"state\",\"from\":\"explore\",\"to\":\"retract\",\"reason\":\"methane 1.53 % >= 1.50 %\"}\n"
    "{\"t_us\":20000000,\"frame\":180,\"type\":\"heartbeat\",\"state\":\"retract\",\"distance_m\":10,\"ch4_pct\":1.53,\"frames\":181}\n"
    "{\"t_us\":20000000,\"frame\":180,\"type\":\"pose\",\"x_m\":10,\"y_m\":0.5,\"yaw_rad\":0}\n"
    "{\"t_us\":40000000,\"frame\":400,\"type\":\"state\",\"from\":\"retract\",\"to\":\"exited\",\"reason\":\"3.00 m from the start <= 3.00 m\"}\n";

std::vector<StampedPose> Trajectory() {
  std::vector<StampedPose> t;
  for (int i = 0; i <= 40; ++i) {
    const double x = i <= 20 ? 0.5 * i : 10.0 - 0.4 * (i - 20);
    t.push_back({static_cast<TimeUs>(i) * 1000000, Pose2{x, 0.0, 0.0}});
  }
  return t;
}

TEST_CASE("trace digest: states, events, heartbeats, poses") {
  Outcome<TraceDigest> d = DigestTrace(kTrace, "trace.jsonl");
  REQUIRE(d.ok());
  REQUIRE(d.value().changes.size() == 3);
  CHECK(d.value().changes[1].to == "retract");
  CHECK(d.value().changes[1].reason == "methane 1.53 % >= 1.50 %");
  REQUIRE(d.value().events.size() == 1);
  CHECK(d.value().events[0].name == "methane_warning");
  REQUIRE(d.value().heartbeats.size() == 3);
  CHECK(d.value().heartbeats[2].ch4_pct == 1.53);
  REQUIRE(d.value().poses.size() == 1);
  CHECK(d.value().poses[0].T_map_base.y_m == 0.5);
  CHECK(d.value().end_us == 40000000);
  Outcome<TraceDigest> bad = DigestTrace(std::string(kTrace) + "{\"t_us\":5,\"type\":\"heartbeat\",\"distance_m\":\"x\"}\n", "t");
  REQUIRE_FALSE(bad.ok());
  CHECK(bad.error().message.find("t:10:") == 0);
  CHECK_FALSE(DigestTrace("{\"type\":\"state\"}\n", "t").ok());
  std::string value;
  CHECK(JsonFieldOf("{\"a\":\"x\\\"y\",\"b\":2}", "a", &value));
  CHECK(value == "x\"y");
  CHECK(JsonFieldOf("{\"a\":\"\\\"b\\\":3\",\"b\":2}", "b", &value));
  CHECK(value == "2");
}

TEST_CASE("report contents: summary, timeline, blocked with position, methane, products") {
  ReportInputs in;
  in.title = "gas test, seed 1";
  in.trace = DigestTrace(kTrace, "trace.jsonl").value();
  in.trajectory = Trajectory();
  in.trajectory_label = "truth";
  in.products = {{"trace.jsonl", 100, Sha256Hex("x")}};
  Outcome<ReportFiles> r = BuildReport(in);
  REQUIRE(r.ok());
  const std::string& md = r.value().markdown;
  INFO(md);
  CHECK(md.find("# Mission report: gas test, seed 1") == 0);
  CHECK(md.find("final state **exited** at 40.0 s, 10.0 m driven") != std::string::npos);
  CHECK(md.find("| retract | 20.0 | 40.0 | 20.0 | methane 1.53 % >= 1.50 % |") != std::string::npos);
  CHECK(md.find("| 20.0 | explore → retract | 10.0 | 0.0 | methane 1.53 % >= 1.50 % |") != std::string::npos);
  CHECK(md.find("| 12.0 | methane_warning | methane 1.03 % >= 1.00 % |") != std::string::npos);
  CHECK(md.find("peak 1.53 % at 10.0 m") != std::string::npos);
  CHECK(md.find(Sha256Hex("x") + "  trace.jsonl") != std::string::npos);
  CHECK(md.find("red crosses: where the robot was blocked or turned back (1)") != std::string::npos);
  REQUIRE(r.value().pictures.size() == 3);
  for (const auto& [name, png] : r.value().pictures) CHECK(png.compare(1, 3, "PNG") == 0);
  Outcome<ReportFiles> again = BuildReport(in);
  CHECK(again.value().markdown == md);
  CHECK(again.value().pictures == r.value().pictures);
}

TEST_CASE("report without trace or trajectory says what is missing") {
  ReportInputs in;
  in.title = "empty";
  Outcome<ReportFiles> r = BuildReport(in);
  REQUIRE(r.ok());
  CHECK(r.value().markdown.find("No trajectory: nothing to draw.") != std::string::npos);
  CHECK(r.value().markdown.find("no methane readings") != std::string::npos);
  CHECK(r.value().markdown.find("No trace: not known.") != std::string::npos);
  CHECK(r.value().pictures.empty());
}

TEST_CASE("WriteMissionReport writes report.md and hashes every file of the folder") {
  const std::string dir = (std::filesystem::temp_directory_path() / "adit_render_report_test").string();
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir + "/sub");
  REQUIRE_FALSE(WriteFileAtomic(dir + "/trace.jsonl", kTrace));
  REQUIRE_FALSE(WriteFileAtomic(dir + "/truth.tum", TumText(Trajectory())));
  REQUIRE_FALSE(WriteFileAtomic(dir + "/sub/cloud.ply",
                                "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                "property float z\nend_header\n0 0 0\n1 0 0\n0 1 1\n"));
  ReportRequest request;
  request.out_dir = dir;
  request.title = "folder test";
  request.trace_file = "trace.jsonl";
  request.trajectory_file = "truth.tum";
  request.trajectory_label = "truth";
  request.ply_files = {"sub/cloud.ply"};
  request.view_width_px = 320;
  request.view_height_px = 200;
  REQUIRE_FALSE(WriteMissionReport(request));
  const std::string md = ReadFile(dir + "/report.md").value();
  INFO(md);
  CHECK(md.find(Sha256Hex(kTrace) + "  trace.jsonl") != std::string::npos);
  CHECK(md.find("  sub/cloud.ply\n") != std::string::npos);
  CHECK(md.find("  report_map.png\n") != std::string::npos);
  CHECK(md.find("  report_view_cloud.png\n") != std::string::npos);
  CHECK(md.find("  report.md\n") == std::string::npos);
  CHECK(md.find("![report_view_cloud.png](report_view_cloud.png)") != std::string::npos);
  CHECK(ReadFile(dir + "/report_gas.png").ok());
  const ReportRequest found = FindReportInputs(dir);
  CHECK(found.trace_file == "trace.jsonl");
  CHECK(found.trajectory_file == "truth.tum");
  CHECK(found.trajectory_label == "truth");
  CHECK(found.title == "adit_render_report_test");
  CHECK(found.ply_files.empty());  // sub/cloud.ply is in a subfolder
  CHECK(found.map_pgm.empty());
  request.trace_file = "missing.jsonl";
  Status missing = WriteMissionReport(request);
  REQUIRE(missing);
  CHECK(missing->message.find("missing.jsonl") != std::string::npos);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace adit::render

namespace adit::render {
namespace {

TEST_CASE("routine events are counted, rare ones listed") {
  std::string trace = kTrace;
  for (int i = 0; i < 25; ++i) {
    trace += "{\"t_us\":" + std::to_string(41000000 + i) + ",\"frame\":1,\"type\":\"event\",\"name\":\"plan\",\"detail\":\"path\"}\n";
  }
  ReportInputs in;
  in.title = "events";
  in.trace = DigestTrace(trace, "t").value();
  const std::string md = BuildReport(in).value().markdown;
  CHECK(md.find("| 12.0 | methane_warning |") != std::string::npos);
  CHECK(md.find("| plan |") == std::string::npos);
  CHECK(md.find("Not listed, by count: 25 plan") != std::string::npos);
}

}  // namespace
}  // namespace adit::render

namespace adit::render {
namespace {

// Found by fuzz/render_trace_fuzz: state times far apart overflowed the timeline's
// integer column (a loop over ~2^31 columns), and poses 1e300 m apart made the blank
// frame's gridline loop endless. Both must finish at once.
TEST_CASE("extreme trace times and positions make a report, not a hang") {
  const std::string trace =
      "{\"t_us\":9000000000000000,\"type\":\"state\",\"from\":\"idle\",\"to\":\"explore\",\"reason\":\"a\"}\n"
      "{\"t_us\":-9000000000000000,\"type\":\"state\",\"from\":\"explore\",\"to\":\"blocked\",\"reason\":\"b\"}\n"
      "{\"t_us\":5,\"type\":\"pose\",\"x_m\":1e300,\"y_m\":0,\"yaw_rad\":0}\n"
      "{\"t_us\":6,\"type\":\"pose\",\"x_m\":-1e300,\"y_m\":-1e300,\"yaw_rad\":0}\n";
  ReportInputs in;
  in.title = "extreme";
  in.trace = DigestTrace(trace, "t").value();
  Outcome<ReportFiles> r = BuildReport(in);
  REQUIRE(r.ok());
  CHECK(r.value().markdown.find("spans more than 10 000 km: not drawn") != std::string::npos);
  CHECK(r.value().markdown.find("| blocked |") != std::string::npos);
  in.trace->poses = {{0, Pose2{0, 0, 0}}, {1, Pose2{5000, 20, 0}}};  // 5 km: coarse gridlines
  REQUIRE(BuildReport(in).ok());
}

}  // namespace
}  // namespace adit::render
