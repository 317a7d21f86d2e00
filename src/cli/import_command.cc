// `adit import FILE --out LOG`: a real log -> frame log. The format is chosen by the file's
// name (.bag: ROS 1 bag; anything else: CARMEN text, gzip detected by its magic bytes).
#include <cstdio>
#include <string>

#include "cli/commands.h"
#include "import/carmen_reader.h"
#include "io/frame_log_writer.h"
#ifdef ADIT_HAVE_ROSBAG
#include "rosbag/bag_reader.h"
#endif

namespace adit::cli {
namespace {

bool EndsWith(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() && text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

Outcome<ImportedLog> ReadAnyLog(const ImportArgs& args) {
  if (EndsWith(args.input, ".bag")) {
#ifdef ADIT_HAVE_ROSBAG
    return ReadRosBag(args.input, BagImportOptions{args.laser_topic, args.odom_topic});
#else
    return Error{args.input + ": this build has no ROS bag reader (configured with -DADIT_ROSBAG=OFF)"};
#endif
  }
  return ReadCarmenFile(args.input);
}

void PrintSummary(const ImportArgs& args, const ImportedLog& log, std::int64_t written) {
  std::printf("imported %s -> %s: %lld frames (%lld laser scans, %lld odometry), %zu sensors, time from %s\n",
              args.input.c_str(), args.output.c_str(), static_cast<long long>(written),
              static_cast<long long>(log.stats.scans), static_cast<long long>(log.stats.odometry),
              log.sensors.sensors.size(), TimeSourceName(log.stats.time_source));
  std::printf("  %lld lines/messages read, %lld frame times repaired\n", static_cast<long long>(log.stats.lines),
              static_cast<long long>(log.stats.time_repairs));
  for (const auto& [what, count] : log.stats.skipped) {
    std::printf("  skipped %lld x %s\n", static_cast<long long>(count), what.c_str());
  }
}

}  // namespace

int RunImport(const ImportArgs& args) {
  Outcome<ImportedLog> log = ReadAnyLog(args);
  if (!log.ok()) {
    std::fprintf(stderr, "adit: %s\n", log.error().message.c_str());
    return 1;
  }
  if (log.value().frames.empty()) {
    // A file with no line or message adit knows (a picture, a log of another robot's
    // format) is not a log worth writing: say so rather than write an empty frame log.
    std::fprintf(stderr, "adit: %s: no laser scan or odometry found; not a CARMEN log or ROS bag adit reads\n",
                 args.input.c_str());
    return 1;
  }
  auto writer = FrameLogWriter::Create(args.output, log.value().sensors);
  if (!writer.ok()) {
    std::fprintf(stderr, "adit: %s\n", writer.error().message.c_str());
    return 2;
  }
  for (const Frame& frame : log.value().frames) {
    if (Status status = writer.value()->Append(frame)) {
      std::fprintf(stderr, "adit: %s\n", status->message.c_str());
      return 1;
    }
  }
  if (Status status = writer.value()->Close()) {
    std::fprintf(stderr, "adit: %s\n", status->message.c_str());
    return 2;
  }
  PrintSummary(args, log.value(), writer.value()->records_written());
  return 0;
}

}  // namespace adit::cli
