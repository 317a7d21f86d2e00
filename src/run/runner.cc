#include "run/runner.h"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <optional>
#include <tuple>

#include <Eigen/Geometry>

#include "core/core.h"
#include "io/file.h"
#include "io/frame_log_writer.h"
#include "io/json_writer.h"
#include "io/params_yaml.h"
#include "io/trace_writer.h"
#include "run/route_driver.h"
#include "sim/fault_plan.h"
#include "sim/random.h"
#include "sim/sensors.h"
#include "sim/vehicle_model.h"

namespace adit::run {
namespace {

// A periodic source of frames (or of truth samples): due at next_us, then every period_us.
struct Stream {
  bool enabled = false;
  TimeUs period_us = 1;
  TimeUs next_us = 0;
};

// A text file written as the run goes, so a long run does not hold it all in memory.
class TextSink {
 public:
  Status Open(const std::string& path) {
    path_ = path;
    file_ = std::fopen(path.c_str(), "wb");
    if (file_ == nullptr) return Error{path + ": cannot create: " + std::strerror(errno)};
    return std::nullopt;
  }
  ~TextSink() {
    if (file_ != nullptr) std::fclose(file_);
  }
  std::string& buffer() { return buffer_; }
  void MaybeFlush() {
    if (buffer_.size() > (1u << 16)) Flush();
  }
  Status Close() {
    Flush();
    const bool ok = std::fclose(file_) == 0;
    file_ = nullptr;
    if (!ok) return Error{path_ + ": write failed"};
    return std::nullopt;
  }

 private:
  void Flush() {
    std::fwrite(buffer_.data(), 1, buffer_.size(), file_);
    buffer_.clear();
  }
  std::string path_;
  std::FILE* file_ = nullptr;
  std::string buffer_;
};

// mkdir -p: certify nests runs in folders of their own.
Status MakeDirectories(const std::string& dir) {
  for (std::size_t slash = dir.find('/', 1); ; slash = dir.find('/', slash + 1)) {
    const std::string part = dir.substr(0, slash);
    if (::mkdir(part.c_str(), 0755) != 0 && errno != EEXIST) return Error{part + ": cannot create: " + std::strerror(errno)};
    if (slash == std::string::npos) return std::nullopt;
  }
}

// Frames waiting for release, ordered by (time, sensor id, kind, sequence): ticks and
// operator commands have sensor id -1, an operator command before a tick.
using HoldKey = std::tuple<TimeUs, int, int, std::int64_t>;

class ClosedLoop {
 public:
  ClosedLoop(const Scenario& scenario, const sim::World& world, const RunOptions& options);
  Status Open();
  Status Run();
  Status Finish();
  RunResult result() const { return result_; }

 private:
  TimeUs NextDue() const;
  bool Advance(TimeUs to_us);
  void Sense(TimeUs now_us);
  void Hold(Frame frame);
  Status Release(TimeUs up_to_us);
  Status Dispatch(const Frame& frame);
  void Steer(const StepOutput& out);
  void WriteTruth(TimeUs t_us);
  Eigen::Isometry3d SensorPose(const MountPose& mount) const;

  const Scenario& s_;
  const sim::World& world_;
  RunOptions options_;
  SensorTable sensors_;
  sim::Rng rng_;
  sim::Rng vehicle_rng_, horizontal_rng_, vertical_rng_, upward_rng_, tilt_rng_, odometry_rng_, gas_rng_, fault_rng_,
      rear_rng_;
  sim::VehicleModel vehicle_;
  sim::OdometryModel odometry_;
  sim::FaultInjector faults_;
  Core core_;
  RouteDriver driver_;
  TraceWriter trace_;
  std::unique_ptr<FrameLogWriter> log_;
  TextSink trace_sink_, truth_sink_;

  Stream horizontal_, rear_, vertical_, upward_, odometry_stream_, gas_, tick_, truth_, progress_;
  Stream tilt_;           // enabled while a sweep runs
  std::int64_t tilt_line_ = 0;
  std::vector<sim::OperatorEvent> operator_events_;  // in time order
  std::size_t next_operator_ = 0;
  std::map<HoldKey, Frame> held_;
  std::map<int, TimeUs> stream_last_us_;  // per sensor id: the last time released
  std::int64_t sequence_ = 0;
  TimeUs hold_us_ = 0;

  TimeUs now_us_ = 0;
  Eigen::Isometry3d T_world_base3_ = Eigen::Isometry3d::Identity();
  Pose2 odometry_prev_;
  std::optional<Command> last_vehicle_command_;
  bool ended_ = false;
  bool has_rails_ = false;
  RunResult result_;
};

ClosedLoop::ClosedLoop(const Scenario& scenario, const sim::World& world, const RunOptions& options)
    : s_(scenario),
      world_(world),
      options_(options),
      sensors_(ScenarioSensors(scenario)),
      rng_(options.seed),
      // Split in a fixed order: one independent stream per source of noise.
      vehicle_rng_(rng_.Split()),
      horizontal_rng_(rng_.Split()),
      vertical_rng_(rng_.Split()),
      upward_rng_(rng_.Split()),
      tilt_rng_(rng_.Split()),
      odometry_rng_(rng_.Split()),
      gas_rng_(rng_.Split()),
      fault_rng_(rng_.Split()),
      rear_rng_(rng_.Split()),  // last: the rear laser came later; the other streams kept their noise
      vehicle_(scenario.vehicle, world.start()),
      odometry_(scenario.odometry, kOdometryId),
      faults_(scenario.faults),
      core_(scenario.core, sensors_),
      driver_(scenario.driver),
      odometry_prev_(world.start()) {
  horizontal_ = {s_.horizontal.enabled, s_.horizontal.laser.period_us, 0};
  rear_ = {s_.rear.enabled, s_.rear.laser.period_us, 0};
  vertical_ = {s_.vertical.enabled, s_.vertical.laser.period_us, 0};
  upward_ = {s_.upward.enabled, s_.upward.laser.period_us, 0};
  odometry_stream_ = {s_.odometry.enabled, s_.odometry.period_us, 0};
  gas_ = {s_.gas.enabled, s_.gas.sensor.period_us, 0};
  tick_ = {true, s_.tick_period_us, 0};
  truth_ = {true, s_.truth_period_us, 0};
  progress_ = {static_cast<bool>(options.progress), std::max<TimeUs>(1, options.progress_period_us), 0};
  tilt_ = {false, s_.tilt.tilt.laser.period_us, 0};
  // The operator start that begins the mission is a frame of the log (replay needs no --start).
  operator_events_.push_back({s_.driver.start_us, OperatorAction::kStart});
  for (const sim::OperatorEvent& e : s_.faults.operator_events) operator_events_.push_back(e);
  std::stable_sort(operator_events_.begin(), operator_events_.end(),
                   [](const sim::OperatorEvent& a, const sim::OperatorEvent& b) { return a.time_us < b.time_us; });
  for (const sim::TimeJitter& j : s_.faults.jitter) hold_us_ = std::max(hold_us_, j.max_us);
  for (const sim::Obstacle& o : world_.obstacles()) has_rails_ = has_rails_ || o.is_rail;
  T_world_base3_ = sim::VehiclePose3(world_, world_.start(), s_.vehicle.body.length_m, s_.vehicle.body.width_m);
  result_.seed = options.seed;
  result_.facts.T_world_start = world_.start();
  result_.facts.T_world_end = world_.start();
}

Status ClosedLoop::Open() {
  const std::string& dir = options_.out_dir;
  if (Status st = MakeDirectories(dir)) return st;
  if (options_.write_frames) {
    Outcome<std::unique_ptr<FrameLogWriter>> log = FrameLogWriter::Create(
        dir + "/" + kFramesFile, sensors_,
        FrameLogWriterOptions{/*flush_each_record=*/false, /*sync_each_record=*/false});  // remade exactly from the seed
    if (!log.ok()) return log.error();
    log_ = std::move(log).value();
  }
  if (Status st = trace_sink_.Open(dir + "/" + kTraceFile)) return st;
  if (Status st = truth_sink_.Open(dir + "/" + kTruthFile)) return st;
  CoreParams params = s_.core;
  return WriteFileAtomic(dir + "/" + kParamsFile, PrintParamsYaml(DescribeParams(params, "core")));
}

TimeUs ClosedLoop::NextDue() const {
  TimeUs t = INT64_MAX;
  for (const Stream* st : {&horizontal_, &rear_, &vertical_, &upward_, &odometry_stream_, &gas_, &tick_, &truth_, &tilt_}) {
    if (st->enabled) t = std::min(t, st->next_us);
  }
  if (next_operator_ < operator_events_.size()) t = std::min(t, operator_events_[next_operator_].time_us);
  return t;
}


Eigen::Isometry3d ClosedLoop::SensorPose(const MountPose& mount) const {
  return T_world_base3_ * sim::MountToIsometry(mount);
}

// Step 2: the vehicle moves from now_us_ to to_us. False when it collided.
bool ClosedLoop::Advance(TimeUs to_us) {
  if (to_us <= now_us_) return true;
  const sim::VehicleStep step = vehicle_.Step(world_, now_us_, to_us - now_us_, vehicle_rng_);
  RunFacts& f = result_.facts;
  f.driven_m += step.distance_m;
  f.rail_contacts = vehicle_.rail_contacts();
  if (has_rails_) {
    const std::vector<bool> on = sim::WheelsOnRails(world_, step.T_world_base, s_.vehicle);
    if (std::find(on.begin(), on.end(), true) != on.end()) f.rails_distance_m += step.distance_m;
  }
  f.T_world_end = step.T_world_base;
  now_us_ = to_us;
  T_world_base3_ = sim::VehiclePose3(world_, step.T_world_base, s_.vehicle.body.length_m, s_.vehicle.body.width_m);
  if (step.collision.hit) {
    f.collided = true;
    f.collision_us = to_us;
    f.collision_what = step.collision.what;
    return false;
  }
  return true;
}

// Step 3, first half: every source due at now_us_ makes its frame; the faults edit it.
void ClosedLoop::Sense(TimeUs t) {
  const Pose2& pose = vehicle_.pose();
  while (next_operator_ < operator_events_.size() && operator_events_[next_operator_].time_us <= t) {
    Hold(Frame{operator_events_[next_operator_].time_us, OperatorCommand{operator_events_[next_operator_].action}});
    ++next_operator_;
  }
  auto due = [t](Stream& st) {
    if (!st.enabled || st.next_us > t) return false;
    st.next_us += st.period_us;
    return true;
  };
  if (due(tick_)) Hold(Frame{t, Tick{}});
  auto laser = [&](Stream& st, const LaserSpec& spec, std::uint16_t id, sim::Rng& rng) {
    if (!due(st)) return;
    std::optional<Frame> f = faults_.Apply(
        Frame{t, sim::SimulateScan(world_, SensorPose(spec.mount), spec.laser, id, rng)}, fault_rng_);
    if (f) Hold(std::move(*f));
  };
  laser(horizontal_, s_.horizontal, kHorizontalId, horizontal_rng_);
  laser(rear_, s_.rear, kRearHorizontalId, rear_rng_);
  laser(vertical_, s_.vertical, kVerticalId, vertical_rng_);
  laser(upward_, s_.upward, kUpwardId, upward_rng_);
  if (due(tilt_)) {
    const sim::TiltParams& tp = s_.tilt.tilt;
    const double f = tp.tilt_steps > 1 ? static_cast<double>(tilt_line_) / static_cast<double>(tp.tilt_steps - 1) : 0.0;
    TiltScan line;
    line.tilt_rad = tp.tilt_min_rad + f * (tp.tilt_max_rad - tp.tilt_min_rad);
    line.scan = sim::SimulateScan(world_, SensorPose(s_.tilt.mount), tp.laser, kTiltId, tilt_rng_, line.tilt_rad);
    std::optional<Frame> out = faults_.Apply(Frame{t, std::move(line)}, fault_rng_);
    if (out) Hold(std::move(*out));
    if (++tilt_line_ >= tp.tilt_steps) tilt_.enabled = false;  // the sweep is over
  }
  if (due(odometry_stream_)) {
    const Odometry reading = odometry_.Update(odometry_prev_, pose, faults_.BiasAt(t), odometry_rng_);
    odometry_prev_ = pose;
    std::optional<Frame> out = faults_.Apply(Frame{t, reading}, fault_rng_);
    if (out) Hold(std::move(*out));
  }
  if (due(gas_)) {
    const GasReading g = sim::SimulateGas(s_.gas.field, {pose.x_m, pose.y_m}, s_.gas.sensor, kGasId, gas_rng_);
    std::optional<Frame> out = faults_.Apply(Frame{t, g}, fault_rng_);
    if (out) Hold(std::move(*out));
  }
  if (due(truth_)) WriteTruth(t);
}

void ClosedLoop::Hold(Frame frame) {
  const int id = SensorIdOf(frame);
  const int kind = std::holds_alternative<OperatorCommand>(frame.data) ? 0 : 1;
  // Jitter may move a frame before its stream's last one; the stream stays in time order.
  TimeUs& last = stream_last_us_.try_emplace(id * 2 + kind, 0).first->second;
  frame.time_us = std::max({frame.time_us, last, TimeUs{0}});
  last = frame.time_us;
  held_.emplace(HoldKey{frame.time_us, id, kind, sequence_++}, std::move(frame));
}

// Step 3, second half, and step 4: frames no later frame can precede go out in order.
Status ClosedLoop::Release(TimeUs up_to_us) {
  while (!held_.empty() && !ended_) {
    auto first = held_.begin();
    if (std::get<0>(first->first) > up_to_us) break;
    const Frame frame = std::move(first->second);
    held_.erase(first);
    if (Status st = Dispatch(frame)) return st;
  }
  return std::nullopt;
}

Status ClosedLoop::Dispatch(const Frame& frame) {
  if (log_) {
    if (Status st = log_->Append(frame)) return st;  // the runner only makes valid frames
  }
  const StepOutput out = core_.Step(frame);
  ++result_.frames;
  trace_.Append(out, &trace_sink_.buffer());
  trace_sink_.MaybeFlush();
  for (const StateChange& change : out.changes) {
    result_.facts.changes.push_back(StateEntry{now_us_, change.from, change.to, result_.facts.driven_m,
                                               vehicle_.pose(), change.reason});
  }
  Steer(out);
  return std::nullopt;
}

// Step 5: the core's command drives the vehicle (core driver); its tilt request starts a
// sweep; its terminal states end the run.
void ClosedLoop::Steer(const StepOutput& out) {
  if (s_.tilt.enabled && out.command.tilt_scan_request && !tilt_.enabled) {
    tilt_ = {true, s_.tilt.tilt.laser.period_us, now_us_ + s_.tilt.tilt.laser.period_us};
    tilt_line_ = 0;
  }
  if (s_.driver.kind != DriverKind::kCore) return;
  if (!last_vehicle_command_ || *last_vehicle_command_ != out.command) {
    vehicle_.Command(now_us_, out.command);
    last_vehicle_command_ = out.command;
  }
  if (out.state == MissionState::kExited || out.state == MissionState::kAborted) {
    ended_ = true;
    result_.facts.outcome = MissionStateName(out.state);
  }
}

void ClosedLoop::WriteTruth(TimeUs t) {
  const Eigen::Quaterniond q(T_world_base3_.linear());
  const Eigen::Vector3d& p = T_world_base3_.translation();
  std::string& out = truth_sink_.buffer();
  char stamp[32];
  std::snprintf(stamp, sizeof(stamp), "%lld.%06lld", static_cast<long long>(t / kUsPerSecond),
                static_cast<long long>(t % kUsPerSecond));
  out += stamp;
  for (const double v : {p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w()}) {
    out += ' ';
    AppendJsonNumber(v, &out);
  }
  out += '\n';
  truth_sink_.MaybeFlush();
}

Status ClosedLoop::Run() {
  while (!ended_) {
    const TimeUs t = NextDue();
    if (t > s_.time_limit_us) {
      result_.facts.outcome = "time_limit";
      break;
    }
    if (!Advance(t)) {
      result_.facts.outcome = "collision";
      break;
    }
    if (s_.driver.kind == DriverKind::kRoute) {
      const Command command = driver_.Drive(vehicle_.pose());
      if (!last_vehicle_command_ || *last_vehicle_command_ != command) vehicle_.Command(t, command);
      last_vehicle_command_ = command;
      if (driver_.done()) {
        result_.facts.outcome = "route_complete";
        break;
      }
    }
    Sense(t);
    if (Status st = Release(t - hold_us_)) return st;
    if (progress_.enabled && t >= progress_.next_us) {
      progress_.next_us += progress_.period_us;
      options_.progress(RunProgress{t, s_.time_limit_us, result_.facts.driven_m, core_.state(), result_.frames});
    }
  }
  return std::nullopt;
}

Status ClosedLoop::Finish() {
  RunFacts& f = result_.facts;
  f.final_state = core_.state();
  f.end_us = now_us_;
  if (log_) {
    if (Status st = log_->Close()) return st;
  }
  if (Status st = trace_sink_.Close()) return st;
  if (Status st = truth_sink_.Close()) return st;
  result_.expectations = EvaluateAll(s_.expectations, f);
  return WriteFileAtomic(options_.out_dir + "/" + kSummaryFile, SummaryJson(s_, result_));
}

std::string Object(JsonLine line) {
  std::string text = line.Finish();
  text.pop_back();  // Finish() ends the line; nested objects do not
  return text;
}

}  // namespace

Outcome<RunResult> RunScenario(const Scenario& scenario, const sim::World& world, const RunOptions& options) {
  auto loop = std::make_unique<ClosedLoop>(scenario, world, options);
  if (Status st = loop->Open()) return *st;
  if (Status st = loop->Run()) return *st;
  if (Status st = loop->Finish()) return *st;
  return loop->result();
}

std::string SummaryJson(const Scenario& scenario, const RunResult& result) {
  const RunFacts& f = result.facts;
  std::string changes = "[";
  for (const StateEntry& e : f.changes) {
    if (changes.size() > 1) changes += ",";
    changes += Object(JsonLine()
                          .Int("t_us", e.time_us)
                          .Str("from", MissionStateName(e.from))
                          .Str("to", MissionStateName(e.to))
                          .Num("driven_m", e.driven_m)
                          .Num("x_m", e.T_world_base.x_m)
                          .Num("y_m", e.T_world_base.y_m)
                          .Str("reason", e.reason));
  }
  changes += "]";
  std::string expectations = "[";
  std::int64_t passed = 0;
  for (const ExpectationResult& x : result.expectations) {
    if (expectations.size() > 1) expectations += ",";
    JsonLine line;
    line.Str("id", x.id).Str("requirement", x.requirement).Str("kind", x.kind).Bool("pass", x.pass);
    line.Str("expected", x.expected).Str("measured", x.measured);
    if (x.value) line.Num("value", *x.value);
    expectations += Object(std::move(line));
    passed += x.pass ? 1 : 0;
  }
  expectations += "]";
  return JsonLine()
      .Str("scenario", scenario.name)
      .Int("seed", static_cast<std::int64_t>(result.seed))
      .Str("outcome", f.outcome)
      .Str("final_state", MissionStateName(f.final_state))
      .Int("time_us", f.end_us)
      .Num("distance_m", f.driven_m)
      .Int("collisions", f.collided ? 1 : 0)
      .Str("collision", f.collision_what)
      .Int("rail_contacts", f.rail_contacts)
      .Num("rails_distance_m", f.rails_distance_m)
      .Int("frames", result.frames)
      .Num("end_x_m", f.T_world_end.x_m)
      .Num("end_y_m", f.T_world_end.y_m)
      .Raw("state_changes", changes)
      .Int("expectations_passed", passed)
      .Int("expectations_failed", static_cast<std::int64_t>(result.expectations.size()) - passed)
      .Raw("expectations", expectations)
      .Finish();
}

}  // namespace adit::run
