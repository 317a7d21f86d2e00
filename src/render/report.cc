#include "render/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "render/chart.h"
#include "render/map_raster.h"
#include "render/overlay.h"
#include "render/png_rgb.h"

namespace adit::render {
namespace {

constexpr const char* kMapPicture = "report_map.png";
constexpr const char* kTimelinePicture = "report_timeline.png";
constexpr const char* kGasPicture = "report_gas.png";

std::string Fixed(double value, int decimals) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  std::string s = buffer;
  if (s.find_first_not_of("-0.") == std::string::npos && s[0] == '-') s.erase(0, 1);  // no "-0.0"
  return s;
}

std::string Seconds(TimeUs t_us) { return Fixed(UsToSeconds(t_us), 1); }

// Markdown table cells: a '|' in a reason would end the cell.
std::string Cell(std::string text) {
  std::replace(text.begin(), text.end(), '|', '/');
  std::replace(text.begin(), text.end(), '\n', ' ');
  return text;
}

// States the robot did not choose to be in: where the report says "blocked".
bool IsBlocking(const std::string& state) { return state == "blocked" || state == "retract" || state == "aborted"; }

Rgb StateColour(const std::string& state) {
  if (state == "explore") return {64, 168, 80};
  if (state == "scan") return {40, 110, 200};
  if (state == "blocked") return {240, 140, 20};
  if (state == "retract") return {140, 60, 170};
  if (state == "exited") return {30, 30, 30};
  if (state == "aborted") return {200, 30, 30};
  return {170, 170, 170};  // idle and anything new
}

// The last pose at or before t (the first pose when t is earlier); none when empty.
std::optional<PointXY> PositionAt(const std::vector<StampedPose>& trajectory, TimeUs t_us) {
  if (trajectory.empty()) return std::nullopt;
  auto after = std::upper_bound(trajectory.begin(), trajectory.end(), t_us,
                                [](TimeUs t, const StampedPose& p) { return t < p.time_us; });
  const StampedPose& p = after == trajectory.begin() ? *after : *(after - 1);
  return PointXY{p.T_map_base.x_m, p.T_map_base.y_m};
}

// A light frame with gridlines every 10 m (coarser for long routes: at most ~20 lines a
// side) around the trajectory, when there is no map to draw on. None when the trajectory
// spans more than 10 000 km (no picture could show it).
std::optional<MapPicture> BlankFrame(const std::vector<StampedPose>& trajectory) {
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    const Pose2& p = trajectory[i].T_map_base;
    x0 = i == 0 ? p.x_m : std::min(x0, p.x_m);
    x1 = i == 0 ? p.x_m : std::max(x1, p.x_m);
    y0 = i == 0 ? p.y_m : std::min(y0, p.y_m);
    y1 = i == 0 ? p.y_m : std::max(y1, p.y_m);
  }
  x0 -= 5.0, y0 -= 5.0, x1 += 5.0, y1 += 5.0;
  const double span_m = std::max(x1 - x0, y1 - y0);
  if (!(span_m <= 1e7)) return std::nullopt;
  const double pixel_m = std::max(0.05, span_m / 1600.0);
  MapPicture picture;
  picture.frame = {static_cast<int>(std::ceil((x1 - x0) / pixel_m)), static_cast<int>(std::ceil((y1 - y0) / pixel_m)),
                   pixel_m, x0, y0};
  picture.image = RgbImage(picture.frame.width, picture.frame.height, Rgb{246, 246, 242});
  const Rgb grid{222, 224, 228};
  const double step_m = std::max(10.0, NiceStep(span_m, 20));
  const double gx = std::ceil(x0 / step_m) * step_m, gy = std::ceil(y0 / step_m) * step_m;
  for (int i = 0; i <= 40 && gx + i * step_m <= x1; ++i) DrawPolyline({{gx + i * step_m, y0}, {gx + i * step_m, y1}}, grid, 1, &picture);
  for (int i = 0; i <= 40 && gy + i * step_m <= y1; ++i) DrawPolyline({{x0, gy + i * step_m}, {x1, gy + i * step_m}}, grid, 1, &picture);
  return picture;
}

struct Section {
  std::string markdown;
  std::vector<std::pair<std::string, std::string>> pictures;
};

Outcome<Section> MapSection(const ReportInputs& in, const std::vector<StampedPose>& trajectory) {
  Section s{"## Trajectory on the map\n\n", {}};
  if (trajectory.empty()) {
    s.markdown += "No trajectory: nothing to draw.\n\n";
    return s;
  }
  MapPicture picture;
  if (in.map) {
    const int scale = std::max(1, std::min(4, 1600 / std::max(in.map->width, in.map->height)));
    Outcome<MapPicture> raster = RasterOccupancy(*in.map, scale);
    if (!raster.ok()) return raster.error();
    picture = std::move(raster.value());
  } else {
    std::optional<MapPicture> blank = BlankFrame(trajectory);
    if (!blank) {
      s.markdown += "The trajectory spans more than 10 000 km: not drawn.\n\n";
      return s;
    }
    picture = std::move(*blank);
  }
  std::vector<PointXY> path;
  for (const StampedPose& p : trajectory) path.push_back({p.T_map_base.x_m, p.T_map_base.y_m});
  DrawPolyline(path, colours::kTrajectory, 3, &picture);
  DrawMarker(path.front(), MarkerShape::kDisc, 6, colours::kStart, &picture);
  DrawMarker(path.back(), MarkerShape::kSquare, 6, colours::kEnd, &picture);
  int blocked = 0;
  if (in.trace) {
    for (const TraceStateChange& c : in.trace->changes) {
      if (!IsBlocking(c.to)) continue;
      if (std::optional<PointXY> at = PositionAt(trajectory, c.t_us)) {
        DrawMarker(*at, MarkerShape::kCross, 8, colours::kBlocked, &picture);
        ++blocked;
      }
    }
  }
  Outcome<std::string> png = RgbPngBytes(picture.image);
  if (!png.ok()) return png.error();
  s.pictures.push_back({kMapPicture, png.value()});
  s.markdown += std::string("![trajectory on the map](") + kMapPicture + ")\n\n";
  s.markdown += "Blue: the trajectory (" + in.trajectory_label + ", " + std::to_string(trajectory.size()) +
                " poses); green disc: start; black square: end; red crosses: where the robot was blocked or turned "
                "back (" + std::to_string(blocked) + "). " +
                (in.map ? "Map: occupancy grid (white free, black occupied, blue-grey unknown)"
                        : "No map: light grid lines every 10 m or more") +
                "; 1 pixel = " + Fixed(picture.frame.pixel_m, 3) + " m, north (+y) up.\n\n";
  return s;
}

Outcome<Section> TimelineSection(const TraceDigest& trace) {
  Section s{"## State timeline\n\n", {}};
  if (trace.changes.empty()) {
    s.markdown += "The trace has no state changes.\n\n";
    return s;
  }
  const TimeUs end_us = std::max<TimeUs>(trace.end_us, trace.changes.back().t_us + 1);
  const TimeUs start_us = std::min<TimeUs>(0, trace.changes.front().t_us);
  RgbImage strip(720, 24, Rgb{255, 255, 255});
  std::string table = "| state | from s | to s | for s | why it began |\n|---|---:|---:|---:|---|\n";
  for (std::size_t i = 0; i < trace.changes.size(); ++i) {
    const TraceStateChange& c = trace.changes[i];
    const TimeUs to_us = i + 1 < trace.changes.size() ? trace.changes[i + 1].t_us : end_us;
    // In doubles and clamped: trace times are any int64, in any order.
    const double span = static_cast<double>(end_us) - static_cast<double>(start_us);
    auto column = [&](TimeUs t) {
      return static_cast<int>(std::clamp((static_cast<double>(t) - static_cast<double>(start_us)) / span * 720.0, 0.0, 720.0));
    };
    const int x0 = column(c.t_us), x1 = column(to_us);
    for (int x = x0; x < std::max(x1, x0 + 1); ++x) {
      for (int y = 0; y < 24; ++y) strip.Set(x, y, StateColour(c.to));
    }
    table += "| " + c.to + " | " + Seconds(c.t_us) + " | " + Seconds(to_us) + " | " + Seconds(to_us - c.t_us) + " | " +
             Cell(c.reason) + " |\n";
  }
  Outcome<std::string> png = RgbPngBytes(strip);
  if (!png.ok()) return png.error();
  s.pictures.push_back({kTimelinePicture, png.value()});
  s.markdown += std::string("![state timeline](") + kTimelinePicture + ")\n\n";
  s.markdown += "Time runs left to right over " + Seconds(end_us - start_us) +
                " s. Colours: explore green, scan blue, blocked orange, retract purple, exited black, aborted red, "
                "idle grey.\n\n" + table + "\n";
  return s;
}

Outcome<Section> GasSection(const ReportInputs& in) {
  Section s{"## Methane against distance\n\n", {}};
  if (!in.trace || in.trace->heartbeats.empty()) {
    s.markdown += "No heartbeats in the trace: no methane readings to draw.\n\n";
    return s;
  }
  ChartSeries series;
  const GasSample* peak = &in.trace->heartbeats.front();
  for (const GasSample& g : in.trace->heartbeats) {
    series.x.push_back(g.distance_m);
    series.y.push_back(g.ch4_pct);
    if (g.ch4_pct > peak->ch4_pct) peak = &g;
  }
  ChartParams params;
  params.y_levels = in.gas_levels_pct;
  Outcome<Chart> chart = LineChart({series}, params);
  if (!chart.ok()) return chart.error();
  Outcome<std::string> png = RgbPngBytes(chart.value().image);
  if (!png.ok()) return png.error();
  s.pictures.push_back({kGasPicture, png.value()});
  const Chart& c = chart.value();
  std::string levels;
  for (double level : in.gas_levels_pct) levels += (levels.empty() ? "" : ", ") + Fixed(level, 2) + " %";
  s.markdown += std::string("![methane against distance](") + kGasPicture + ")\n\n";
  s.markdown += "x: distance driven, " + Fixed(c.x_min, 0) + " .. " + Fixed(c.x_max, 0) + " m (grid " +
                Fixed(c.x_step, 1) + " m); y: CH4, " + Fixed(c.y_min, 2) + " .. " + Fixed(c.y_max, 2) + " % (grid " +
                Fixed(c.y_step, 2) + " %); dashed red: " + levels + ". " + std::to_string(in.trace->heartbeats.size()) +
                " heartbeats; peak " + Fixed(peak->ch4_pct, 2) + " % at " + Fixed(peak->distance_m, 1) + " m (t = " +
                Seconds(peak->t_us) + " s).\n\n";
  return s;
}

std::string BlockedSection(const ReportInputs& in, const std::vector<StampedPose>& trajectory) {
  std::string md = "## Where and why the robot was blocked\n\n";
  if (!in.trace) return md + "No trace: not known.\n\n";
  std::string rows;
  for (const TraceStateChange& c : in.trace->changes) {
    if (!IsBlocking(c.to)) continue;
    const std::optional<PointXY> at = PositionAt(trajectory, c.t_us);
    rows += "| " + Seconds(c.t_us) + " | " + c.from + " → " + c.to + " | " + (at ? Fixed(at->x_m, 1) : "?") + " | " +
            (at ? Fixed(at->y_m, 1) : "?") + " | " + Cell(c.reason) + " |\n";
  }
  md += rows.empty() ? "Never blocked, never turned back.\n\n"
                     : "| t s | change | x m | y m | why |\n|---:|---|---:|---:|---|\n" + rows + "\n";
  if (in.trace->events.empty()) return md;
  // Routine events (a plan every sweep) would bury the rare ones: a name seen more than
  // kEventsListedMax times is counted, not listed.
  constexpr std::size_t kEventsListedMax = 20;
  std::map<std::string, std::size_t> counts;
  for (const TraceEvent& e : in.trace->events) ++counts[e.name];
  std::string listed, counted;
  for (const TraceEvent& e : in.trace->events) {
    if (counts[e.name] <= kEventsListedMax) listed += "| " + Seconds(e.t_us) + " | " + e.name + " | " + Cell(e.detail) + " |\n";
  }
  for (const auto& [name, n] : counts) {
    if (n > kEventsListedMax) counted += (counted.empty() ? "" : ", ") + std::to_string(n) + " " + name;
  }
  md += "Events:\n\n";
  if (!listed.empty()) md += "| t s | event | detail |\n|---:|---|---|\n" + listed + "\n";
  if (!counted.empty()) md += "Not listed, by count: " + counted + " (see the trace).\n\n";
  return md;
}

std::string SummaryLines(const ReportInputs& in, const std::vector<StampedPose>& trajectory) {
  std::string md;
  if (in.trace) {
    const TraceDigest& t = *in.trace;
    const std::string final_state = t.changes.empty() ? "unknown" : t.changes.back().to;
    const double driven_m = t.heartbeats.empty() ? 0.0 : t.heartbeats.back().distance_m;
    md += "- final state **" + final_state + "** at " + Seconds(t.end_us) + " s, " + Fixed(driven_m, 1) +
          " m driven (last heartbeat), " + std::to_string(t.changes.size()) + " state changes, " +
          std::to_string(t.events.size()) + " events\n";
  }
  if (!trajectory.empty()) {
    double length_m = 0.0;
    for (std::size_t i = 1; i < trajectory.size(); ++i) {
      length_m += std::hypot(trajectory[i].T_map_base.x_m - trajectory[i - 1].T_map_base.x_m,
                             trajectory[i].T_map_base.y_m - trajectory[i - 1].T_map_base.y_m);
    }
    md += "- trajectory (" + in.trajectory_label + "): " + std::to_string(trajectory.size()) + " poses, " +
          Fixed(length_m, 1) + " m long, from " + Seconds(trajectory.front().time_us) + " s to " +
          Seconds(trajectory.back().time_us) + " s\n";
  }
  return md.empty() ? md : md + "\n";
}

std::string ProductsSection(const ReportInputs& in) {
  std::string md = "## Product files\n\n";
  if (in.products.empty()) return md + "None listed.\n";
  md += "Check with `sha256sum -c`: each line below is `HASH  NAME` in the folder of this report.\n\n```\n";
  for (const ProductFile& p : in.products) md += p.sha256 + "  " + p.name + "\n";
  md += "```\n\n| file | bytes |\n|---|---:|\n";
  for (const ProductFile& p : in.products) md += "| " + Cell(p.name) + " | " + std::to_string(p.bytes) + " |\n";
  return md;
}

}  // namespace

Outcome<ReportFiles> BuildReport(const ReportInputs& in) {
  const std::vector<StampedPose>& trajectory =
      !in.trajectory.empty() || !in.trace ? in.trajectory : in.trace->poses;
  ReportFiles files;
  files.markdown = "# Mission report: " + in.title + "\n\n" + SummaryLines(in, trajectory);
  std::vector<Outcome<Section>> sections;
  sections.push_back(MapSection(in, trajectory));
  if (in.trace) sections.push_back(TimelineSection(*in.trace));
  sections.push_back(GasSection(in));
  for (Outcome<Section>& s : sections) {
    if (!s.ok()) return s.error();
    files.markdown += s.value().markdown;
    for (auto& p : s.value().pictures) files.pictures.push_back(std::move(p));
  }
  files.markdown += BlockedSection(in, trajectory);
  if (!in.pictures.empty()) {
    files.markdown += "## 3-D views\n\n";
    for (const ReportPicture& p : in.pictures) files.markdown += "![" + p.file + "](" + p.file + ")\n\n" + p.caption + "\n\n";
  }
  files.markdown += ProductsSection(in);
  return files;
}

}  // namespace adit::render
