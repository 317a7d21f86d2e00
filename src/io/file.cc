#include "io/file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace adit {

Outcome<std::string> ReadFile(const std::string& path) {
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) return Error{path + ": cannot open: " + std::strerror(errno)};
  std::string contents;
  // Sized once: grown by append, a 292 MB frame log (the report hashes it) was copied about
  // twice over, ~10 % of a closed-loop Mathies run (helper-23's profile).
  if (std::fseek(file, 0, SEEK_END) == 0) {
    const long size = std::ftell(file);
    if (size > 0) contents.reserve(static_cast<std::size_t>(size));
    std::rewind(file);
  }
  char buffer[1 << 16];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof(buffer), file)) > 0) contents.append(buffer, n);
  const bool failed = std::ferror(file) != 0;
  std::fclose(file);
  if (failed) return Error{path + ": read failed"};
  return contents;
}

Status WriteFileAtomic(const std::string& path, const std::string& contents) {
  const std::string tmp = path + ".tmp";
  std::FILE* file = std::fopen(tmp.c_str(), "wb");
  if (file == nullptr) return Error{tmp + ": cannot create: " + std::strerror(errno)};
  const bool ok = std::fwrite(contents.data(), 1, contents.size(), file) == contents.size();
  if (std::fclose(file) != 0 || !ok) return Error{tmp + ": write failed: " + std::strerror(errno)};
  if (std::rename(tmp.c_str(), path.c_str()) != 0) return Error{path + ": rename failed: " + std::strerror(errno)};
  return std::nullopt;
}

}  // namespace adit
