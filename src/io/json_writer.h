// Canonical JSON text for golden files: numbers in their shortest round-trip form
// (std::to_chars, identical on every compiler that implements it, unlike printf's %g),
// -0 written as 0, fields in the order the caller adds them, strings escaped per RFC 8259.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace adit {

// Appends the shortest decimal that reads back as exactly `value` (which must be finite).
void AppendJsonNumber(double value, std::string* out);
void AppendJsonString(std::string_view text, std::string* out);

// Builds one JSON object on one line: JsonLine().Int("t_us", 5).Str("type", "x").Finish().
class JsonLine {
 public:
  JsonLine& Int(std::string_view key, std::int64_t value);
  JsonLine& Num(std::string_view key, double value);
  JsonLine& Str(std::string_view key, std::string_view value);
  JsonLine& Bool(std::string_view key, bool value);
  // Adds an already-formatted JSON value (an object or array).
  JsonLine& Raw(std::string_view key, std::string_view json);
  // The object followed by a newline.
  std::string Finish();

 private:
  void Key(std::string_view key);
  std::string text_ = "{";
};

}  // namespace adit
