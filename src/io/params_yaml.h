// The strict reader and the printer of parameter trees (base/params.h) in YAML.
// Strict: an unknown key, a duplicate key, a value of the wrong type or a non-finite
// number is an error naming the file, the line and the key; keys not given keep their
// documented defaults. Printing the resolved tree and reading it back gives the same tree
// (numbers print in their shortest round-trip form).
#pragma once

#include <string>

#include "base/error.h"
#include "base/params.h"

namespace adit {

// Sets the fields of `root` from the YAML `text`. `file_name` prefixes every message.
// On error, fields already read may have changed: callers read into a scratch copy.
Status ReadParamsYaml(const std::string& text, const std::string& file_name, const ParamGroup& root);

// The whole tree, every field with its unit and reason as a comment.
std::string PrintParamsYaml(const ParamGroup& root);

}  // namespace adit
