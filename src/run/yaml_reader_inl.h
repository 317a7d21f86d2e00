// The template half of run/yaml_reader.h: a visitor that reads a params struct's fields
// (base/params.h VisitFields) straight from a yaml-cpp mapping.
#pragma once

#include <string>
#include <vector>

namespace adit::run {
namespace internal {

class NodeVisitor {
 public:
  NodeVisitor(YamlReader& r, const YAML::Node& node, std::string path) : r_(r), node_(node), path_(std::move(path)) {}

  void Field(const char* key, double& value, const char*, const char*) {
    known_.push_back(key);
    r_.Double(node_, path_, key, &value);
  }
  void Field(const char* key, std::int64_t& value, const char*, const char*) {
    known_.push_back(key);
    r_.Int(node_, path_, key, &value);
  }
  void Field(const char* key, bool& value, const char*, const char*) {
    known_.push_back(key);
    r_.Bool(node_, path_, key, &value);
  }
  template <class T>
  void Group(const char* key, T& sub, const char*) {
    known_.push_back(key);
    if (r_.failed() || !node_.IsMap()) return;
    const YAML::Node child = node_[key];
    if (child) ReadParamsStruct(r_, child, JoinPath(path_, key), &sub);
  }
  std::vector<std::string>& known() { return known_; }

 private:
  YamlReader& r_;
  const YAML::Node node_;
  std::string path_;
  std::vector<std::string> known_;
};

}  // namespace internal

template <class T>
void ReadParamsStruct(YamlReader& r, const YAML::Node& node, const std::string& path, T* params,
                      const std::vector<std::string>& extra_keys) {
  if (r.failed() || !node || node.IsNull()) return;
  if (!node.IsMap()) {
    r.Fail(node, path + ": expected a mapping of keys");
    return;
  }
  internal::NodeVisitor visitor(r, node, path);
  params->VisitFields(visitor);
  std::vector<std::string> known = visitor.known();
  known.insert(known.end(), extra_keys.begin(), extra_keys.end());
  if (!r.CheckKeys(node, path, known)) return;
  std::string why;
  if (!r.failed() && !params->IsValid(&why)) r.Fail(node, path + ": " + why);
}

}  // namespace adit::run
