#include "core/core_params.h"

#include "io/params_yaml.h"

namespace adit {
namespace {

template <class P>
bool GroupValid(const char* group, const P& params, std::string* why) {
  std::string inner;
  if (params.IsValid(&inner)) return true;
  if (why != nullptr) *why = std::string(group) + ": " + inner;
  return false;
}

}  // namespace

bool CoreParams::IsValid(std::string* why) const {
  return GroupValid("vehicle", vehicle, why) && GroupValid("supervisor", supervisor, why) &&
         GroupValid("reflex", reflex, why) && GroupValid("gap_follower", gap_follower, why) &&
         GroupValid("route", route, why) && GroupValid("homing", homing, why) &&
         GroupValid("wall_centring", wall_centring, why) && GroupValid("nav", nav, why) &&
         GroupValid("limits", limits, why) && GroupValid("slam", slam, why);
}

Outcome<CoreParams> ParseCoreParams(const std::string& yaml_text, const std::string& name) {
  CoreParams params;
  if (Status status = ReadParamsYaml(yaml_text, name, DescribeParams(params, "core"))) return *status;
  std::string why;
  if (!params.IsValid(&why)) return Error{name + ": invalid: " + why};
  return params;
}

}  // namespace adit
