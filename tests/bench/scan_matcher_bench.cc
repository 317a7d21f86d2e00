// Scan matcher benchmark. The figure: p99 <= 1.33 ms per 180-beam scan on one core
// (10x the 75 Hz budget). Scans are the 910 FLASER lines of the Intel Research Lab log
// (../shared/data/carmen/radish_corrected/intel-corrected.log.gz, 180 beams over 180
// degrees); each is matched to the previous one with the odometry difference as the guess.
// Every scan's time is recorded and p50/p99/max are computed over all scans of all
// iterations (Google Benchmark's own mean would hide the tail). Times are the thread's CPU
// time (CLOCK_THREAD_CPUTIME_ID), so other work on a shared machine does not inflate the
// tail; wall-clock percentiles are reported too (wall_p50_ms, wall_p99_ms). Accuracy
// counters compare with the log's corrected poses (which, in this log, the odometry fields
// repeat: err_* is how far matching moves from them).
//   ninja -C build-match scan_matcher_bench && build-match/scan_matcher_bench
#include <benchmark/benchmark.h>
#include <time.h>
#include <zlib.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "slam/scan_matcher.h"

namespace {

using adit::Pose2;

constexpr double kPi = 3.14159265358979323846;
const char* const kLog = "/work/shared/data/carmen/radish_corrected/intel-corrected.log.gz";

struct LoggedScan {
  adit::PointCloud2 cloud;
  Pose2 T_world_laser;  // the log's corrected pose
  Pose2 T_odom_base;    // the log's odometry
};

// FLASER n r1..rn x y theta odom_x odom_y odom_theta ipc_timestamp host logger_timestamp
bool ParseFlaser(const std::string& line, LoggedScan* out) {
  std::istringstream in(line);
  std::string tag;
  int n = 0;
  if (!(in >> tag >> n) || tag != "FLASER" || n < 2) return false;
  adit::LaserScan scan;
  scan.angle_min_rad = -kPi / 2.0;
  scan.angle_increment_rad = kPi / (n - 1);
  scan.range_max_m = 80.0f;  // the log writes 81.83 for "no return"
  scan.ranges_m.resize(n);
  for (float& r : scan.ranges_m) in >> r;
  Pose2& w = out->T_world_laser;
  Pose2& o = out->T_odom_base;
  if (!(in >> w.x_m >> w.y_m >> w.yaw_rad >> o.x_m >> o.y_m >> o.yaw_rad)) return false;
  out->cloud = adit::ScanToPointCloud(scan, adit::MountPose{});
  return true;
}

std::vector<LoggedScan> ReadLog() {
  gzFile file = gzopen(kLog, "rb");
  if (file == nullptr) {
    std::fprintf(stderr, "cannot open %s\n", kLog);
    std::abort();
  }
  std::vector<LoggedScan> scans;
  std::string line;
  char buffer[1 << 14];
  while (gzgets(file, buffer, sizeof(buffer)) != nullptr) {
    line += buffer;
    if (line.empty() || line.back() != '\n') continue;  // a line longer than the buffer
    LoggedScan scan;
    if (line.rfind("FLASER", 0) == 0 && ParseFlaser(line, &scan)) scans.push_back(std::move(scan));
    line.clear();
  }
  gzclose(file);
  return scans;
}

double ThreadCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

double Percentile(std::vector<double> values, double q) {
  std::sort(values.begin(), values.end());
  const std::size_t i = static_cast<std::size_t>(std::ceil(q * values.size())) - 1;
  return values[std::min(i, values.size() - 1)];
}

void BM_MatchConsecutiveIntelScans(benchmark::State& state) {
  static const std::vector<LoggedScan> scans = ReadLog();
  const adit::ScanMatchParams params;
  std::vector<double> times_ms;
  std::vector<double> wall_ms;
  std::vector<double> errors_m;
  int failures = 0, degenerate = 0, searched = 0, pairs = 0;
  for (auto _ : state) {
    for (std::size_t i = 1; i < scans.size(); ++i) {
      const Pose2 guess = adit::Between(scans[i - 1].T_odom_base, scans[i].T_odom_base);
      const auto start = std::chrono::steady_clock::now();
      const double cpu_start_ms = ThreadCpuMs();
      const adit::ScanMatchResult r =
          adit::MatchScans(scans[i - 1].cloud, scans[i].cloud, guess, params);
      const double cpu_stop_ms = ThreadCpuMs();
      const auto stop = std::chrono::steady_clock::now();
      benchmark::DoNotOptimize(r.T_ref_scan.x_m);
      times_ms.push_back(cpu_stop_ms - cpu_start_ms);
      wall_ms.push_back(std::chrono::duration<double, std::milli>(stop - start).count());
      const Pose2 truth = adit::Between(scans[i - 1].T_world_laser, scans[i].T_world_laser);
      const Pose2 e = adit::Between(truth, r.T_ref_scan);
      errors_m.push_back(std::hypot(e.x_m, e.y_m));
      ++pairs;
      failures += r.ok() ? 0 : 1;
      degenerate += r.degenerate ? 1 : 0;
      searched += r.used_correlative_search ? 1 : 0;
    }
  }
  state.counters["scans"] = static_cast<double>(pairs);
  state.counters["p50_ms"] = Percentile(times_ms, 0.50);
  state.counters["p99_ms"] = Percentile(times_ms, 0.99);
  state.counters["max_ms"] = Percentile(times_ms, 1.0);
  state.counters["wall_p50_ms"] = Percentile(wall_ms, 0.50);
  state.counters["wall_p99_ms"] = Percentile(wall_ms, 0.99);
  state.counters["err_p50_m"] = Percentile(errors_m, 0.50);
  state.counters["err_p95_m"] = Percentile(errors_m, 0.95);
  state.counters["failed_frac"] = static_cast<double>(failures) / pairs;
  state.counters["degenerate_frac"] = static_cast<double>(degenerate) / pairs;
  state.counters["searched_frac"] = static_cast<double>(searched) / pairs;
}
BENCHMARK(BM_MatchConsecutiveIntelScans)->Unit(benchmark::kMillisecond)->Iterations(5);

}  // namespace

BENCHMARK_MAIN();
