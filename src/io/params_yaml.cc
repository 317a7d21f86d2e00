#include "io/params_yaml.h"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <set>

#include "io/json_writer.h"

namespace adit {
namespace {

std::string Where(const std::string& file, const YAML::Mark& mark) {
  return file + ":" + std::to_string(mark.line + 1) + ": ";
}

std::string KnownKeys(const ParamGroup& group) {
  std::string keys;
  for (const ParamField& f : group.fields) keys += (keys.empty() ? "" : ", ") + f.key;
  for (const ParamGroup& g : group.groups) keys += (keys.empty() ? "" : ", ") + g.key;
  return keys;
}

Status ReadScalar(const YAML::Node& node, const ParamField& field, const std::string& path, const std::string& file) {
  const std::string where = Where(file, node.Mark()) + path + ": ";
  if (!node.IsScalar()) return Error{where + "expected a scalar value"};
  const std::string& text = node.Scalar();
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  switch (field.type) {
    case ParamType::kDouble: {
      double value = 0.0;
      const auto result = std::from_chars(begin, end, value);
      if (result.ec != std::errc() || result.ptr != end || !std::isfinite(value)) {
        return Error{where + "expected a finite number, got '" + text + "'"};
      }
      *static_cast<double*>(field.value) = value;
      return std::nullopt;
    }
    case ParamType::kInt64: {
      std::int64_t value = 0;
      const auto result = std::from_chars(begin, end, value);
      if (result.ec != std::errc() || result.ptr != end) return Error{where + "expected an integer, got '" + text + "'"};
      *static_cast<std::int64_t*>(field.value) = value;
      return std::nullopt;
    }
    case ParamType::kBool:
      if (text == "true" || text == "false") {
        *static_cast<bool*>(field.value) = text == "true";
        return std::nullopt;
      }
      return Error{where + "expected true or false, got '" + text + "'"};
  }
  return Error{where + "unsupported type"};
}

Status ReadGroup(const YAML::Node& node, const ParamGroup& group, const std::string& path, const std::string& file) {
  const std::string name = path.empty() ? "the top level" : "'" + path + "'";
  if (node.IsNull()) return std::nullopt;  // an empty group keeps every default
  if (!node.IsMap()) return Error{Where(file, node.Mark()) + name + " must be a mapping of keys"};
  std::set<std::string> seen;
  for (const auto& entry : node) {
    const YAML::Node& key_node = entry.first;
    const std::string key = key_node.IsScalar() ? key_node.Scalar() : "";
    const std::string key_path = path.empty() ? key : path + "." + key;
    if (!seen.insert(key).second) return Error{Where(file, key_node.Mark()) + "duplicate key '" + key_path + "'"};
    Status status;
    bool known = false;
    for (const ParamField& field : group.fields) {
      if (field.key != key) continue;
      known = true;
      status = ReadScalar(entry.second, field, key_path, file);
    }
    for (const ParamGroup& sub : group.groups) {
      if (sub.key != key) continue;
      known = true;
      status = ReadGroup(entry.second, sub, key_path, file);
    }
    if (!known) {
      return Error{Where(file, key_node.Mark()) + "unknown key '" + key_path + "' in " + name + " (known: " +
                   KnownKeys(group) + ")"};
    }
    if (status) return status;
  }
  return std::nullopt;
}

void PrintValue(const ParamField& field, std::string* out) {
  switch (field.type) {
    case ParamType::kDouble: AppendJsonNumber(*static_cast<const double*>(field.value), out); break;
    case ParamType::kInt64: *out += std::to_string(*static_cast<const std::int64_t*>(field.value)); break;
    case ParamType::kBool: *out += *static_cast<const bool*>(field.value) ? "true" : "false"; break;
  }
}

void PrintGroup(const ParamGroup& group, int depth, std::string* out) {
  const std::string indent(2 * depth, ' ');
  for (const ParamField& field : group.fields) {
    *out += indent + field.key + ": ";
    PrintValue(field, out);
    *out += "  # ";
    if (!field.unit.empty()) *out += "[" + field.unit + "] ";
    *out += field.doc + "\n";
  }
  for (const ParamGroup& sub : group.groups) {
    *out += indent + sub.key + ":  # " + sub.doc + "\n";
    PrintGroup(sub, depth + 1, out);
  }
}

}  // namespace

Status ReadParamsYaml(const std::string& text, const std::string& file_name, const ParamGroup& root) {
  try {
    const YAML::Node document = YAML::Load(text);
    return ReadGroup(document, root, "", file_name);
  } catch (const YAML::Exception& e) {
    return Error{file_name + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg};
  } catch (const std::exception& e) {
    return Error{file_name + ": not valid YAML: " + e.what()};
  }
}

std::string PrintParamsYaml(const ParamGroup& root) {
  std::string out = "# adit parameters: every key with its unit and why. Keys left out keep these defaults.\n";
  PrintGroup(root, 0, &out);
  return out;
}

}  // namespace adit
