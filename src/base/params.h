// One parameter tree, one strict reader. Every params struct lists its fields once, in
// VisitFields, and everything else -- the YAML reader (io/params_yaml.h), the printer
// behind `adit params print`, documentation -- is driven from that single list:
//
//   struct SupervisorParams {
//     double ch4_retract_pct = 1.5;  // 30 CFR 57.22306
//     template <class V> void VisitFields(V& v) {
//       v.Field("ch4_retract_pct", ch4_retract_pct, "%", "methane level that starts a retract");
//     }
//     bool IsValid(std::string* why) const;
//   };
//
// Nested structs are visited as groups: v.Group("supervisor", supervisor, "doc").
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace adit {

enum class ParamType { kDouble, kInt64, kBool };

// A type-erased reference to one field of a live params struct.
struct ParamField {
  std::string key;
  ParamType type = ParamType::kDouble;
  void* value = nullptr;  // double*, std::int64_t* or bool*, by type
  std::string unit;       // "m", "us", "%", "" for counts and flags
  std::string doc;        // one line: what it is and why this default
};

struct ParamGroup {
  std::string key;
  std::string doc;
  std::vector<ParamField> fields;  // in declaration order
  std::vector<ParamGroup> groups;  // in declaration order
};

// Collects the fields of a params struct into a ParamGroup.
class ParamCollector {
 public:
  explicit ParamCollector(ParamGroup* group) : group_(group) {}

  void Field(const char* key, double& value, const char* unit, const char* doc) {
    group_->fields.push_back({key, ParamType::kDouble, &value, unit, doc});
  }
  void Field(const char* key, std::int64_t& value, const char* unit, const char* doc) {
    group_->fields.push_back({key, ParamType::kInt64, &value, unit, doc});
  }
  void Field(const char* key, bool& value, const char* unit, const char* doc) {
    group_->fields.push_back({key, ParamType::kBool, &value, unit, doc});
  }
  template <class T>
  void Group(const char* key, T& sub, const char* doc) {
    ParamGroup group;
    group.key = key;
    group.doc = doc;
    ParamCollector collector(&group);
    sub.VisitFields(collector);
    group_->groups.push_back(std::move(group));
  }

 private:
  ParamGroup* group_;
};

// The field tree of `params`; the references stay valid while `params` lives.
template <class T>
ParamGroup DescribeParams(T& params, const char* root_key) {
  ParamGroup root;
  root.key = root_key;
  ParamCollector collector(&root);
  params.VisitFields(collector);
  return root;
}

}  // namespace adit
