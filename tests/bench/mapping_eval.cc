// Figures of the volumetric map against the simulator's ground truth (docs/mapping.md).
// The simulator's TRUE 3-D poses place the scans, so what is measured is the mapping error
// alone (sensor noise, meshing, section closure), not the pose estimate's.
//   1. Run a scenario in the simulator (run/runner.h) with the upward laser on (271 beams
//      over 270 degrees, SICK LMS-1xx class, on the default deck mount) and truth.tum
//      written at the laser's period, so every upward scan has its true pose at its stamp.
//   2. Feed every upward scan with its true pose to mapping::VolumetricMap.
//   3. Mesh to true surface: the distance of every mesh vertex, and of 4 samples per face
//      (centroid and edge midpoints, weighted by face area), to the world's walls (2-D
//      distance to the segments: walls are vertical), floor and roof (vertical distance).
//   4. Void volume against the world's. The true volume of the swept region: for each pair
//      of consecutive kept sections (at their TRUE poses, joined under the map's own gap
//      rule) the plan strip between their plane traces, reaching sideways along each plane
//      as far as the sensor sees the walls (a level 2-D ray along the plane from the sensor
//      to the first wall, at most the laser's range: down a cross-cut or across a room it
//      reaches the far wall); the union of the strips on a 2 cm plan grid, each covered cell
//      counting the world's ceiling minus floor there (0 outside the world's free space).
//      That is the world's void where the section planes passed in sight of the laser,
//      computed from the world's geometry, not from any return. For the built single-drift
//      worlds the volume between the first and last section planes is printed as well
//      (true_volume_planes_m3: the figure of the earlier docs).
// Usage: mapping_eval (straight|ramp|bend|SCENARIO.yaml) OUT_DIR [--fov-deg D] [--beams N]
// Prints one JSON line of figures; writes the map's products into OUT_DIR.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "io/file.h"
#include "io/frame_log_reader.h"
#include "io/json_writer.h"
#include "io/text_fields.h"
#include "mapping/products.h"
#include "mapping/volumetric_map.h"
#include "run/runner.h"
#include "run/scenario.h"
#include "run/scenario_yaml.h"
#include "sim/ray_cast.h"
#include "sim/world.h"

namespace adit {
namespace {

constexpr double kPi = 3.14159265358979323846;

run::Scenario BuiltScenario(const std::string& kind) {
  run::Scenario s;
  s.name = kind;
  s.source = "mapping_eval:" + kind;
  sim::DriftSpec d;
  d.name = kind;
  d.width_m = 4.0;
  d.height_m = 2.2;
  std::vector<Point2> route;
  if (kind == "straight") {
    d.centreline = {{0, 0}, {120, 0}};
    route = {{2, 0}, {118, 0}};
  } else if (kind == "ramp") {  // 300 m of 5 % grade
    d.centreline = {{0, 0}, {310, 0}};
    d.floor_z_m = {0.0, 15.5};
    route = {{2, 0}, {305, 0}};
  } else {  // bend: 50 m, 30 degrees left, 50 m
    const double a = 30.0 * kPi / 180.0;
    d.centreline = {{0, 0}, {50, 0}, {50 + 52 * std::cos(a), 52 * std::sin(a)}};
    route = {{2, 0}, {50, 0}, {50 + 48 * std::cos(a), 48 * std::sin(a)}};
  }
  s.world.drifts = {d};
  s.world.start = Pose2{route[0].x_m, route[0].y_m, 0.0};
  s.driver.kind = run::DriverKind::kRoute;
  s.driver.route = route;
  s.driver.speed_mps = 0.5;
  s.time_limit_us = 900 * kUsPerSecond;
  s.tilt.enabled = false;
  return s;
}

// truth.tum: "sec.micros x y z qx qy qz qw" -> T_world_base by stamp.
std::map<TimeUs, Eigen::Isometry3d> ParseTruth(const std::string& text) {
  std::map<TimeUs, Eigen::Isometry3d> out;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    const std::vector<std::string_view> w = SplitWords(std::string_view(text).substr(pos, end - pos));
    pos = end + 1;
    if (w.size() != 8) continue;
    const std::size_t dot = w[0].find('.');
    if (dot == std::string_view::npos) continue;
    const TimeUs t = std::stoll(std::string(w[0].substr(0, dot))) * kUsPerSecond + std::stoll(std::string(w[0].substr(dot + 1)));
    double v[7];
    bool ok = true;
    for (int i = 0; i < 7; ++i) ok = ok && ParseFiniteDouble(w[i + 1], &v[i]);
    if (!ok) continue;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::Quaterniond(v[6], v[3], v[4], v[5]).normalized().toRotationMatrix();
    T.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
    out[t] = T;
  }
  return out;
}

double SegmentDistance(double px, double py, double ax, double ay, double ex, double ey) {
  const double len2 = ex * ex + ey * ey;
  const double t = len2 > 0 ? std::clamp(((px - ax) * ex + (py - ay) * ey) / len2, 0.0, 1.0) : 0.0;
  return std::hypot(px - (ax + t * ex), py - (ay + t * ey));
}

// Step 3: distance to the nearest wall (grid cells around p), floor or roof.
double SurfaceDistance(const sim::World& world, const Eigen::Vector3d& p) {
  double d = 1e9;
  const sim::SegmentGrid& g = world.grid();
  const int cx = static_cast<int>(std::floor((p.x() - g.x0_m) * g.inv_cell));
  const int cy = static_cast<int>(std::floor((p.y() - g.y0_m) * g.inv_cell));
  for (int y = cy - 1; y <= cy + 1; ++y) {
    for (int x = cx - 1; x <= cx + 1; ++x) {
      if (x < 0 || y < 0 || x >= g.nx || y >= g.ny) continue;
      const int c = y * g.nx + x;
      for (std::uint32_t k = g.cell_begin[c]; k < g.cell_begin[c + 1]; ++k) {
        const sim::PackedSegment& s = g.cell_segments[k];
        d = std::min(d, SegmentDistance(p.x(), p.y(), s.ax, s.ay, s.ex, s.ey));
      }
    }
  }
  double z = 0.0;
  if (world.FloorAt(p.x(), p.y(), &z)) d = std::min(d, std::abs(p.z() - z));
  if (world.CeilingAt(p.x(), p.y(), &z)) d = std::min(d, std::abs(p.z() - z));
  return d;
}

struct Stats {
  double rms = 0.0, p95 = 0.0, max = 0.0;
};

Stats Summarise(std::vector<std::pair<double, double>> d_w) {  // (distance, weight)
  Stats s;
  double sum = 0.0, wsum = 0.0;
  for (const auto& [d, w] : d_w) {
    sum += w * d * d;
    wsum += w;
    s.max = std::max(s.max, d);
  }
  s.rms = wsum > 0 ? std::sqrt(sum / wsum) : 0.0;
  std::sort(d_w.begin(), d_w.end());
  double acc = 0.0;
  for (const auto& [d, w] : d_w) {
    acc += w;
    if (acc >= 0.95 * wsum) {
      s.p95 = d;
      break;
    }
  }
  return s;
}

// Step 4: the world's void between the first and last section planes.
double TrueVolume(const sim::World& world, const mapping::CrossSection& first, const mapping::CrossSection& last) {
  double x0 = 1e18, y0 = 1e18, x1 = -1e18, y1 = -1e18;
  for (const sim::WallSegment& w : world.walls()) {
    x0 = std::min({x0, w.a.x_m, w.b.x_m}), x1 = std::max({x1, w.a.x_m, w.b.x_m});
    y0 = std::min({y0, w.a.y_m, w.b.y_m}), y1 = std::max({y1, w.a.y_m, w.b.y_m});
  }
  const Eigen::Vector2d c0 = first.centroid_map_m.head<2>(), c1 = last.centroid_map_m.head<2>();
  const Eigen::Vector2d h0 = first.T_map_base.linear().col(0).head<2>().normalized();
  const Eigen::Vector2d h1 = last.T_map_base.linear().col(0).head<2>().normalized();
  const double cell = 0.02;
  double volume = 0.0;
  for (double y = y0 + 0.5 * cell; y < y1; y += cell) {
    for (double x = x0 + 0.5 * cell; x < x1; x += cell) {
      const Eigen::Vector2d p(x, y);
      if ((p - c0).dot(h0) < 0.0 || (p - c1).dot(h1) > 0.0) continue;
      double f = 0.0, c = 0.0;
      if (!world.FloorAt(x, y, &f) || !world.CeilingAt(x, y, &c)) continue;
      volume += (c - f) * cell * cell;
    }
  }
  return volume;
}

// Step 4: the world's void over the union of the true sections' strips (see the header).
struct TrueSwept {
  double volume_m3 = 0.0;
  double area_m2 = 0.0;
};

TrueSwept TrueSweptVolume(const sim::World& world, const std::vector<mapping::CrossSection>& sections,
                          double sensor_x_m, double gap_max_m, double range_max_m) {
  constexpr double kCell_m = 0.02, kChunk_m = 0.1;
  constexpr int kTile = 64;
  std::map<std::pair<std::int64_t, std::int64_t>, std::vector<std::uint8_t>> covered;
  auto floor_div = [](std::int64_t a, std::int64_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); };
  struct Trace {
    Eigen::Vector2d o = Eigen::Vector2d::Zero(), l = Eigen::Vector2d::Zero(), f = Eigen::Vector2d::Zero();  // plan origin, lateral, forward
    double lo = 0.0, hi = 0.0;  // lateral extent (right wall negative, left wall positive)
  };
  auto trace_of = [&](const mapping::CrossSection& s) {
    Trace tr;
    const Eigen::Matrix3d& R = s.T_map_base.linear();
    tr.l = R.col(1).head<2>().normalized();
    tr.f = Eigen::Vector2d(tr.l.y(), -tr.l.x());
    tr.o = (s.T_map_base * Eigen::Vector3d(sensor_x_m, 0.0, 0.0)).head<2>();
    const Point2 from{s.origin_map_m.x(), s.origin_map_m.y()};
    const double sensor_y = (s.origin_map_m.head<2>() - tr.o).dot(tr.l);
    const sim::RayHit2 left = sim::CastRay2(world, from, tr.l.x(), tr.l.y(), range_max_m);
    const sim::RayHit2 right = sim::CastRay2(world, from, -tr.l.x(), -tr.l.y(), range_max_m);
    tr.hi = sensor_y + (left.hit ? left.t : range_max_m);
    tr.lo = sensor_y - (right.hit ? right.t : range_max_m);
    return tr;
  };
  const mapping::CrossSection* prev = nullptr;
  Trace a;
  for (const mapping::CrossSection& s : sections) {
    if (s.area_m2 <= 0.0) {
      prev = nullptr;
      continue;
    }
    const Trace b = trace_of(s);
    if (prev != nullptr && (s.origin_map_m - prev->origin_map_m).norm() <= gap_max_m && a.f.dot(b.f) > 0.0) {
      const double lo = std::min(a.lo, b.lo), hi = std::max(a.hi, b.hi);
      for (double y0 = lo; y0 < hi; y0 += kChunk_m) {
        const double y1 = y0 + kChunk_m;
        Eigen::Vector2d bl = a.o + y0 * a.l, bh = bl;
        for (const Eigen::Vector2d& c : {Eigen::Vector2d(a.o + y1 * a.l), Eigen::Vector2d(b.o + y0 * b.l),
                                         Eigen::Vector2d(b.o + y1 * b.l)}) {
          bl = bl.cwiseMin(c), bh = bh.cwiseMax(c);
        }
        for (std::int64_t iy = static_cast<std::int64_t>(std::floor(bl.y() / kCell_m)) - 1;
             iy <= static_cast<std::int64_t>(std::ceil(bh.y() / kCell_m)); ++iy) {
          for (std::int64_t ix = static_cast<std::int64_t>(std::floor(bl.x() / kCell_m)) - 1;
               ix <= static_cast<std::int64_t>(std::ceil(bh.x() / kCell_m)); ++ix) {
            const Eigen::Vector2d c((static_cast<double>(ix) + 0.5) * kCell_m, (static_cast<double>(iy) + 0.5) * kCell_m);
            const double da = (c - a.o).dot(a.f), db = (c - b.o).dot(b.f);
            if (!(da >= 0.0 && db < 0.0)) continue;
            const double t = da / (da - db);
            const double u = (1.0 - t) * (c - a.o).dot(a.l) + t * (c - b.o).dot(b.l);
            if (!(u >= y0 && u < y1)) continue;
            if (u < (1.0 - t) * a.lo + t * b.lo || u > (1.0 - t) * a.hi + t * b.hi) continue;
            const std::pair<std::int64_t, std::int64_t> key{floor_div(ix, kTile), floor_div(iy, kTile)};
            std::vector<std::uint8_t>& tile = covered[key];
            if (tile.empty()) tile.assign(kTile * kTile, 0);
            tile[static_cast<std::size_t>((iy - key.second * kTile) * kTile + (ix - key.first * kTile))] = 1;
          }
        }
      }
    }
    prev = &s;
    a = b;
  }
  TrueSwept out;
  for (const auto& [key, tile] : covered) {
    for (int j = 0; j < kTile * kTile; ++j) {
      if (tile[static_cast<std::size_t>(j)] == 0) continue;
      const double x = (static_cast<double>(key.first * kTile + j % kTile) + 0.5) * kCell_m;
      const double y = (static_cast<double>(key.second * kTile + j / kTile) + 0.5) * kCell_m;
      out.area_m2 += kCell_m * kCell_m;
      double f = 0.0, c = 0.0;
      if (!world.FloorAt(x, y, &f) || !world.CeilingAt(x, y, &c)) continue;
      out.volume_m3 += (c - f) * kCell_m * kCell_m;
    }
  }
  return out;
}

int Fail(const std::string& message) {
  std::fprintf(stderr, "mapping_eval: %s\n", message.c_str());
  return 1;
}

int Main(int argc, char** argv) {
  if (argc < 3) return Fail("usage: mapping_eval (straight|ramp|bend|SCENARIO.yaml) OUT_DIR [--fov-deg D] [--beams N]");
  const std::string what = argv[1], out = argv[2];
  double fov_deg = 270.0;
  std::int64_t beams = 271;
  for (int i = 3; i + 1 < argc; i += 2) {
    if (std::string(argv[i]) == "--fov-deg") fov_deg = std::atof(argv[i + 1]);
    if (std::string(argv[i]) == "--beams") beams = std::atoll(argv[i + 1]);
  }
  const bool built = what == "straight" || what == "ramp" || what == "bend";
  run::Scenario scenario;
  if (built) {
    scenario = BuiltScenario(what);
  } else {
    Outcome<run::Scenario> s = run::LoadScenario(what);
    if (!s.ok()) return Fail(s.error().message);
    scenario = std::move(s.value());
  }
  // Step 1.
  scenario.upward.enabled = true;
  scenario.upward.laser.beams = beams;
  scenario.upward.laser.fov_rad = fov_deg * kPi / 180.0;
  scenario.truth_period_us = scenario.upward.laser.period_us;
  Outcome<sim::World> world = run::BuildScenarioWorld(scenario);
  if (!world.ok()) return Fail(world.error().message);
  run::RunOptions options;
  options.out_dir = out;
  Outcome<run::RunResult> result = run::RunScenario(scenario, world.value(), options);
  if (!result.ok()) return Fail(result.error().message);
  Outcome<FrameLogContents> log = ReadFrameLogFile(out + "/" + run::kFramesFile);
  if (!log.ok()) return Fail(log.error().message);
  Outcome<std::string> truth_text = ReadFile(out + "/" + run::kTruthFile);
  if (!truth_text.ok()) return Fail(truth_text.error().message);
  const std::map<TimeUs, Eigen::Isometry3d> truth = ParseTruth(truth_text.value());
  // Step 2.
  Outcome<mapping::VolumetricMap> made = mapping::VolumetricMap::Create(mapping::MappingParams{});
  if (!made.ok()) return Fail(made.error().message);
  mapping::VolumetricMap& map = made.value();
  const SensorInfo* upward = log.value().sensors.Find(run::kUpwardId);
  if (upward == nullptr) return Fail("no upward laser in the log");
  std::int64_t unmatched = 0;
  double add_s = 0.0;
  for (const Frame& f : log.value().frames) {
    const auto* scan = std::get_if<LaserScan>(&f.data);
    if (scan == nullptr || scan->sensor_id != run::kUpwardId) continue;
    auto it = truth.find(f.time_us);
    if (it == truth.end()) {
      ++unmatched;
      continue;
    }
    const auto t0 = std::chrono::steady_clock::now();
    if (Status st = map.AddScan(f.time_us, *scan, 0.0, *upward, it->second)) return Fail(st->message);
    add_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  const mapping::MapProducts p = mapping::MakeProducts(map, "simulator truth");
  if (p.mesh_ply) (void)WriteFileAtomic(out + "/mesh.ply", *p.mesh_ply);
  if (p.cloud_ply) (void)WriteFileAtomic(out + "/cloud.ply", *p.cloud_ply);
  (void)WriteFileAtomic(out + "/sections.csv", p.sections_csv);
  (void)WriteFileAtomic(out + "/elevation.csv", p.elevation_csv);
  // Step 3.
  const mapping::TriangleMesh& mesh = map.mesh();
  std::vector<std::pair<double, double>> vertex_d, face_d;
  for (const Eigen::Vector3d& v : mesh.vertices_m) vertex_d.push_back({SurfaceDistance(world.value(), v), 1.0});
  for (const auto& tri : mesh.faces) {
    const Eigen::Vector3d &a = mesh.vertices_m[tri[0]], &b = mesh.vertices_m[tri[1]], &c = mesh.vertices_m[tri[2]];
    const double area = 0.5 * (b - a).cross(c - a).norm();
    for (const Eigen::Vector3d& q : {Eigen::Vector3d((a + b + c) / 3.0), Eigen::Vector3d((a + b) / 2.0),
                                     Eigen::Vector3d((b + c) / 2.0), Eigen::Vector3d((c + a) / 2.0)}) {
      face_d.push_back({SurfaceDistance(world.value(), q), area});
    }
  }
  const Stats vs = Summarise(vertex_d), fs = Summarise(face_d);
  JsonLine line;
  line.Str("case", built ? what : scenario.name)
      .Num("fov_deg", fov_deg)
      .Int("beams", beams)
      .Str("outcome", result.value().facts.outcome)
      .Num("driven_m", result.value().facts.driven_m)
      .Int("scans", map.stats().scans)
      .Int("unmatched_scans", unmatched)
      .Int("mesh_faces", static_cast<std::int64_t>(mesh.faces.size()))
      .Num("vertex_rms_m", vs.rms)
      .Num("vertex_p95_m", vs.p95)
      .Num("vertex_max_m", vs.max)
      .Num("face_rms_m", fs.rms)
      .Num("face_p95_m", fs.p95)
      .Num("face_max_m", fs.max)
      .Num("void_volume_m3", p.void_volume_m3)
      .Num("void_plan_area_m2", p.void_area_m2)
      .Num("void_section_sum_m3", p.volume.volume_m3)
      .Num("void_revisit_m", p.volume.revisit_m)
      .Num("void_gap_m", p.volume.gap_m)
      .Num("voxel_free_volume_m3", static_cast<double>(p.voxels.free) * 1e-3)
      .Num("add_scan_mean_us", map.stats().scans > 0 ? 1e6 * add_s / static_cast<double>(map.stats().scans) : 0.0);
  if (map.sections().size() >= 2) {
    const TrueSwept truth_swept = TrueSweptVolume(world.value(), map.sections(), upward->T_base_sensor.x_m,
                                                  map.params().mesh.ring_gap_max_m, scenario.upward.laser.range_max_m);
    const double v_true = truth_swept.volume_m3;
    line.Num("true_volume_m3", v_true)
        .Num("true_plan_area_m2", truth_swept.area_m2)
        .Num("volume_error_pct", 100.0 * (p.void_volume_m3 - v_true) / v_true)
        .Num("section_sum_error_pct", 100.0 * (p.volume.volume_m3 - v_true) / v_true)
        .Num("voxel_free_error_pct", 100.0 * (static_cast<double>(p.voxels.free) * 1e-3 - v_true) / v_true);
    if (built) line.Num("true_volume_planes_m3", TrueVolume(world.value(), map.sections().front(), map.sections().back()));
  }
  std::fputs(line.Finish().c_str(), stdout);
  return 0;
}

}  // namespace
}  // namespace adit

int main(int argc, char** argv) { return adit::Main(argc, argv); }
