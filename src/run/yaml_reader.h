// A strict, sticky-error reader over yaml-cpp nodes for scenario files: every read names
// the key path and the file line, the first error is kept and later reads do nothing, so a
// section reads straight through and the caller checks failed() once. Why a sticky error
// rather than exceptions: operating errors are values (STYLE.md 11), and the caller's code
// stays a flat list of reads.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

#include "base/error.h"
#include "base/pose2.h"

namespace adit::run {

class YamlReader {
 public:
  explicit YamlReader(std::string file) : file_(std::move(file)) {}

  bool failed() const { return error_.has_value(); }
  const Error& error() const { return *error_; }
  const std::string& file() const { return file_; }
  // "FILE:LINE: " of a node.
  std::string Where(const YAML::Node& node) const;
  // Keeps the first error only.
  void Fail(const YAML::Node& node, const std::string& message);
  // Keeps `error` as it is when it is the first (a message that already names FILE:LINE).
  void Fail(Error error) {
    if (!error_) error_ = std::move(error);
  }

  // `node` (at `path`) must be a mapping whose keys are all in `known` and unique.
  // A null node (the key was left out, or `key:` with nothing) passes.
  bool CheckKeys(const YAML::Node& node, const std::string& path, const std::vector<std::string>& known);
  // A required key of a mapping; fails naming the mapping and the key when absent.
  YAML::Node Require(const YAML::Node& map, const std::string& path, const char* key);

  // Scalars: a present key overwrites *value, an absent key keeps it. Numbers are finite;
  // [lo, hi] bounds are checked and named in the message.
  void Double(const YAML::Node& map, const std::string& path, const char* key, double* value,
              double lo = -1e300, double hi = 1e300);
  void Int(const YAML::Node& map, const std::string& path, const char* key, std::int64_t* value,
           std::int64_t lo = INT64_MIN, std::int64_t hi = INT64_MAX);
  void Bool(const YAML::Node& map, const std::string& path, const char* key, bool* value);
  void String(const YAML::Node& map, const std::string& path, const char* key, std::string* value);
  // Seconds in the file, integer microseconds in memory (rounded once, as importers do).
  void Seconds(const YAML::Node& map, const std::string& path, const char* key, std::int64_t* value_us,
               double lo_s = 0.0, double hi_s = 1e9);
  // One of `choices`; *index is its position.
  void Choice(const YAML::Node& map, const std::string& path, const char* key,
              const std::vector<std::string>& choices, int* index);

  // [x, y] and [[x, y], ...]; a polyline needs at least `min_points`.
  bool ReadPoint(const YAML::Node& node, const std::string& path, Point2* point);
  void Points(const YAML::Node& map, const std::string& path, const char* key, std::vector<Point2>* points,
              std::size_t min_points);
  void Vector3(const YAML::Node& map, const std::string& path, const char* key, double out[3]);
  void Doubles(const YAML::Node& map, const std::string& path, const char* key, std::vector<double>* values);

  // A number from a scalar node, shared by Double and the point readers.
  bool ReadDouble(const YAML::Node& node, const std::string& path, double* value);

 private:
  std::string file_;
  std::optional<Error> error_;
};

std::string JoinPath(const std::string& path, const std::string& key);

// Each element of the list at map[key], read by `read(element, path)`; a missing or null
// key is an empty list, anything but a list an error.
template <class F>
void ForEach(YamlReader& r, const YAML::Node& map, const std::string& path, const char* key, F read) {
  if (r.failed() || !map.IsMap()) return;
  const YAML::Node list = map[key];
  if (!list || list.IsNull()) return;
  const std::string at = JoinPath(path, key);
  if (!list.IsSequence()) {
    r.Fail(list, at + ": expected a list");
    return;
  }
  for (std::size_t i = 0; i < list.size() && !r.failed(); ++i) read(list[i], at + "[" + std::to_string(i) + "]");
}

// Reads a params struct (base/params.h VisitFields) from a mapping, strictly: its fields,
// its groups, and `extra_keys` the caller reads itself. Then the struct's IsValid, whose
// message is reported at the mapping's line as "FILE:LINE: path: why".
template <class T>
void ReadParamsStruct(YamlReader& r, const YAML::Node& node, const std::string& path, T* params,
                      const std::vector<std::string>& extra_keys = {});

}  // namespace adit::run

#include "run/yaml_reader_inl.h"
