#include "render/trace_digest.h"

#include <cmath>

#include "io/text_fields.h"

namespace adit::render {
namespace {

// Reads a JSON string starting at the opening quote `pos`; false when unterminated.
bool ReadString(std::string_view line, std::size_t pos, std::string* out) {
  out->clear();
  for (std::size_t i = pos + 1; i < line.size(); ++i) {
    const char c = line[i];
    if (c == '"') return true;
    if (c != '\\') {
      out->push_back(c);
      continue;
    }
    if (++i >= line.size()) return false;
    switch (line[i]) {
      case 'n': out->push_back('\n'); break;
      case 't': out->push_back('\t'); break;
      case 'r': out->push_back('\r'); break;
      case 'b': out->push_back('\b'); break;
      case 'f': out->push_back('\f'); break;
      case 'u':
        if (i + 4 >= line.size()) return false;
        out->push_back('?');  // control characters only, as TraceWriter writes them
        i += 4;
        break;
      default: out->push_back(line[i]); break;
    }
  }
  return false;
}

bool Number(std::string_view line, std::string_view key, double* value) {
  std::string text;
  return JsonFieldOf(line, key, &text) && ParseFiniteDouble(text, value);
}

bool Time(std::string_view line, TimeUs* t_us) {
  double t = 0.0;
  if (!Number(line, "t_us", &t) || t != std::floor(t) || std::fabs(t) > 9e15) return false;
  *t_us = static_cast<TimeUs>(t);
  return true;
}

// One line into the digest; "" or why it is malformed.
std::string DigestLine(std::string_view line, TraceDigest* d) {
  std::string type;
  TimeUs t_us = 0;
  if (!JsonFieldOf(line, "type", &type)) return "no \"type\"";
  if (!Time(line, &t_us)) return "no whole \"t_us\"";
  d->end_us = t_us;
  if (type == "state") {
    TraceStateChange c{t_us, "", "", ""};
    if (!JsonFieldOf(line, "from", &c.from) || !JsonFieldOf(line, "to", &c.to) || !JsonFieldOf(line, "reason", &c.reason)) {
      return "a state line needs from, to and reason";
    }
    d->changes.push_back(std::move(c));
  } else if (type == "event") {
    TraceEvent e{t_us, "", ""};
    if (!JsonFieldOf(line, "name", &e.name) || !JsonFieldOf(line, "detail", &e.detail)) return "an event needs name and detail";
    d->events.push_back(std::move(e));
  } else if (type == "heartbeat") {
    GasSample g{t_us, 0.0, 0.0};
    if (!Number(line, "distance_m", &g.distance_m) || !Number(line, "ch4_pct", &g.ch4_pct)) {
      return "a heartbeat needs finite distance_m and ch4_pct";
    }
    d->heartbeats.push_back(g);
  } else if (type == "pose") {
    StampedPose p{t_us, Pose2{}};
    if (!Number(line, "x_m", &p.T_map_base.x_m) || !Number(line, "y_m", &p.T_map_base.y_m) ||
        !Number(line, "yaw_rad", &p.T_map_base.yaw_rad)) {
      return "a pose needs finite x_m, y_m and yaw_rad";
    }
    d->poses.push_back(p);
  }
  return "";
}

}  // namespace

bool JsonFieldOf(std::string_view line, std::string_view key, std::string* value) {
  const std::string pattern = "\"" + std::string(key) + "\":";
  std::size_t pos = 0;
  // A key only counts at the top level: after '{' or ',' (the flat objects here have no
  // strings that contain `"key":` at the start of a value).
  while ((pos = line.find(pattern, pos)) != std::string_view::npos) {
    if (pos > 0 && (line[pos - 1] == '{' || line[pos - 1] == ',')) break;
    pos += pattern.size();
  }
  if (pos == std::string_view::npos) return false;
  std::size_t start = pos + pattern.size();
  if (start >= line.size()) return false;
  if (line[start] == '"') return ReadString(line, start, value);
  std::size_t end = start;
  while (end < line.size() && line[end] != ',' && line[end] != '}') ++end;
  if (end == start) return false;
  value->assign(line.substr(start, end - start));
  return true;
}

Outcome<TraceDigest> DigestTrace(std::string_view trace_jsonl, const std::string& name) {
  TraceDigest digest;
  std::size_t start = 0;
  while (start < trace_jsonl.size()) {
    std::size_t end = trace_jsonl.find('\n', start);
    if (end == std::string_view::npos) end = trace_jsonl.size();
    const std::string_view line = trace_jsonl.substr(start, end - start);
    start = end + 1;
    ++digest.lines;
    if (line.empty()) continue;
    const std::string why = DigestLine(line, &digest);
    if (!why.empty()) return Error{name + ":" + std::to_string(digest.lines) + ": " + why};
  }
  return digest;
}

}  // namespace adit::render
