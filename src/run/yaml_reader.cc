#include "run/yaml_reader.h"

#include <charconv>
#include <cmath>
#include <set>

#include "base/time.h"
#include "io/json_writer.h"

namespace adit::run {
namespace {

std::string Num(double value) {
  std::string text;
  AppendJsonNumber(value, &text);
  return text;
}

std::string Join(const std::vector<std::string>& items) {
  std::string text;
  for (const std::string& item : items) text += (text.empty() ? "" : ", ") + item;
  return text;
}

}  // namespace

std::string JoinPath(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::string YamlReader::Where(const YAML::Node& node) const {
  return file_ + ":" + std::to_string(node.Mark().line + 1) + ": ";
}

void YamlReader::Fail(const YAML::Node& node, const std::string& message) {
  if (!error_) error_ = Error{Where(node) + message};
}

bool YamlReader::CheckKeys(const YAML::Node& node, const std::string& path, const std::vector<std::string>& known) {
  if (failed()) return false;
  if (!node || node.IsNull()) return true;
  if (!node.IsMap()) {
    Fail(node, (path.empty() ? std::string("the top level") : path) + ": expected a mapping of keys");
    return false;
  }
  std::set<std::string> seen;
  for (const auto& entry : node) {
    const std::string key = entry.first.IsScalar() ? entry.first.Scalar() : "";
    if (!seen.insert(key).second) {
      Fail(entry.first, "duplicate key '" + JoinPath(path, key) + "'");
      return false;
    }
    bool is_known = false;
    for (const std::string& k : known) is_known = is_known || k == key;
    if (!is_known) {
      Fail(entry.first, "unknown key '" + JoinPath(path, key) + "' (known: " + Join(known) + ")");
      return false;
    }
  }
  return true;
}

YAML::Node YamlReader::Require(const YAML::Node& map, const std::string& path, const char* key) {
  if (failed()) return YAML::Node();
  const YAML::Node child = map.IsMap() ? map[key] : YAML::Node();
  if (!child || child.IsNull()) Fail(map, (path.empty() ? "the top level" : path) + ": missing key '" + key + "'");
  return child;
}

bool YamlReader::ReadDouble(const YAML::Node& node, const std::string& path, double* value) {
  if (failed()) return false;
  if (!node.IsScalar()) {
    Fail(node, path + ": expected a number");
    return false;
  }
  const std::string& text = node.Scalar();
  double v = 0.0;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), v);
  if (result.ec != std::errc() || result.ptr != text.data() + text.size() || !std::isfinite(v)) {
    Fail(node, path + ": expected a finite number, got '" + text + "'");
    return false;
  }
  *value = v;
  return true;
}

void YamlReader::Double(const YAML::Node& map, const std::string& path, const char* key, double* value, double lo,
                        double hi) {
  if (failed() || !map.IsMap()) return;
  const YAML::Node node = map[key];
  if (!node) return;
  const std::string at = JoinPath(path, key);
  double v = 0.0;
  if (!ReadDouble(node, at, &v)) return;
  if (v < lo || v > hi) {
    Fail(node, at + ": " + Num(v) + " is out of range [" + Num(lo) + ", " + Num(hi) + "]");
    return;
  }
  *value = v;
}

void YamlReader::Int(const YAML::Node& map, const std::string& path, const char* key, std::int64_t* value,
                     std::int64_t lo, std::int64_t hi) {
  if (failed() || !map.IsMap()) return;
  const YAML::Node node = map[key];
  if (!node) return;
  const std::string at = JoinPath(path, key);
  const std::string text = node.IsScalar() ? node.Scalar() : "";
  std::int64_t v = 0;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), v);
  if (!node.IsScalar() || result.ec != std::errc() || result.ptr != text.data() + text.size()) {
    Fail(node, at + ": expected an integer, got '" + text + "'");
    return;
  }
  if (v < lo || v > hi) {
    Fail(node, at + ": " + std::to_string(v) + " is out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return;
  }
  *value = v;
}

void YamlReader::Bool(const YAML::Node& map, const std::string& path, const char* key, bool* value) {
  if (failed() || !map.IsMap()) return;
  const YAML::Node node = map[key];
  if (!node) return;
  const std::string text = node.IsScalar() ? node.Scalar() : "";
  if (text != "true" && text != "false") {
    Fail(node, JoinPath(path, key) + ": expected true or false, got '" + text + "'");
    return;
  }
  *value = text == "true";
}

void YamlReader::String(const YAML::Node& map, const std::string& path, const char* key, std::string* value) {
  if (failed() || !map.IsMap()) return;
  const YAML::Node node = map[key];
  if (!node) return;
  if (!node.IsScalar()) {
    Fail(node, JoinPath(path, key) + ": expected a string");
    return;
  }
  *value = node.Scalar();
}

void YamlReader::Seconds(const YAML::Node& map, const std::string& path, const char* key, std::int64_t* value_us,
                         double lo_s, double hi_s) {
  double seconds = UsToSeconds(*value_us);
  const bool present = map.IsMap() && map[key];
  Double(map, path, key, &seconds, lo_s, hi_s);
  if (present && !failed()) *value_us = SecondsToUs(seconds);
}

void YamlReader::Choice(const YAML::Node& map, const std::string& path, const char* key,
                        const std::vector<std::string>& choices, int* index) {
  std::string text;
  const bool present = map.IsMap() && map[key];
  String(map, path, key, &text);
  if (!present || failed()) return;
  for (std::size_t i = 0; i < choices.size(); ++i) {
    if (choices[i] == text) {
      *index = static_cast<int>(i);
      return;
    }
  }
  Fail(map[key], JoinPath(path, key) + ": '" + text + "' is not one of " + Join(choices));
}

bool YamlReader::ReadPoint(const YAML::Node& node, const std::string& path, Point2* point) {
  if (failed()) return false;
  if (!node.IsSequence() || node.size() != 2) {
    Fail(node, path + ": expected a point [x_m, y_m]");
    return false;
  }
  return ReadDouble(node[0], path, &point->x_m) && ReadDouble(node[1], path, &point->y_m);
}

void YamlReader::Points(const YAML::Node& map, const std::string& path, const char* key, std::vector<Point2>* points,
                        std::size_t min_points) {
  if (failed() || !map.IsMap()) return;
  const YAML::Node node = map[key];
  const std::string at = JoinPath(path, key);
  if (!node || !node.IsSequence() || node.size() < min_points) {
    Fail(node ? node : map, at + ": expected a list of at least " + std::to_string(min_points) + " points [x_m, y_m]");
    return;
  }
  points->clear();
  for (std::size_t i = 0; i < node.size(); ++i) {
    Point2 p;
    if (!ReadPoint(node[i], at + "[" + std::to_string(i) + "]", &p)) return;
    points->push_back(p);
  }
}

void YamlReader::Vector3(const YAML::Node& map, const std::string& path, const char* key, double out[3]) {
  if (failed() || !map.IsMap()) return;
  const YAML::Node node = map[key];
  const std::string at = JoinPath(path, key);
  if (!node || !node.IsSequence() || node.size() != 3) {
    Fail(node ? node : map, at + ": expected a point [x_m, y_m, z_m]");
    return;
  }
  for (int i = 0; i < 3; ++i) {
    if (!ReadDouble(node[i], at, &out[i])) return;
  }
}

void YamlReader::Doubles(const YAML::Node& map, const std::string& path, const char* key, std::vector<double>* values) {
  if (failed() || !map.IsMap()) return;
  const YAML::Node node = map[key];
  if (!node) return;
  const std::string at = JoinPath(path, key);
  if (!node.IsSequence()) {
    Fail(node, at + ": expected a list of numbers");
    return;
  }
  values->clear();
  for (std::size_t i = 0; i < node.size(); ++i) {
    double v = 0.0;
    if (!ReadDouble(node[i], at + "[" + std::to_string(i) + "]", &v)) return;
    values->push_back(v);
  }
}

}  // namespace adit::run
