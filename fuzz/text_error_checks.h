// Invariants shared by the fuzz targets of line-based text formats (CARMEN, g2o/TORO):
// an error must read "NAME:LINE: ..." with 1 <= LINE <= the number of lines of the input.
// Header-only: each fuzz target is one translation unit.
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "base/error.h"

namespace adit::fuzz {

[[noreturn]] inline void Fail(const char* target, const std::string& why) {
  std::fprintf(stderr, "%s invariant broken: %s\n", target, why.c_str());
  std::abort();
}

// Lines of `text`, counting a last line without a newline.
inline std::int64_t CountLines(std::string_view text) {
  std::int64_t lines = 0;
  for (char c : text) lines += c == '\n';
  return lines + (!text.empty() && text.back() != '\n');
}

// Aborts unless `error` is "name:LINE: ..." with LINE a line of `text`.
inline void CheckLineError(const char* target, const char* name, const Error& error, std::string_view text) {
  const std::string prefix = std::string(name) + ":";
  const std::string& m = error.message;
  if (m.rfind(prefix, 0) != 0) Fail(target, "error without the name: " + m);
  std::size_t i = prefix.size();
  std::int64_t line = 0;
  while (i < m.size() && m[i] >= '0' && m[i] <= '9' && line < (std::int64_t{1} << 40)) line = line * 10 + (m[i++] - '0');
  if (i == prefix.size() || i >= m.size() || m[i] != ':') Fail(target, "error without a line number: " + m);
  if (line < 1 || line > CountLines(text)) Fail(target, "error with a line number out of the text: " + m);
}

}  // namespace adit::fuzz
