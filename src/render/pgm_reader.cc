#include "render/pgm_reader.h"

#include <cctype>
#include <cstdint>

namespace adit::render {
namespace {

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f'; }

// The next header number after whitespace and comments; false when there is none or it is
// larger than `limit`.
bool NextNumber(std::string_view bytes, std::size_t* pos, std::int64_t limit, std::int64_t* value) {
  while (*pos < bytes.size()) {
    if (IsSpace(bytes[*pos])) {
      ++*pos;
    } else if (bytes[*pos] == '#') {
      while (*pos < bytes.size() && bytes[*pos] != '\n') ++*pos;
    } else {
      break;
    }
  }
  std::int64_t v = 0;
  const std::size_t start = *pos;
  while (*pos < bytes.size() && std::isdigit(static_cast<unsigned char>(bytes[*pos]))) {
    v = v * 10 + (bytes[*pos] - '0');
    if (v > limit) return false;
    ++*pos;
  }
  *value = v;
  return *pos > start;
}

}  // namespace

Outcome<GridImage> ParsePgm(std::string_view bytes, const std::string& name) {
  if (bytes.size() < 2 || bytes[0] != 'P' || bytes[1] != '5') {
    return Error{name + ": not a binary PGM (the file does not start with 'P5')"};
  }
  std::size_t pos = 2;
  std::int64_t width = 0, height = 0, maxval = 0;
  if (!NextNumber(bytes, &pos, 1 << 16, &width) || width < 1) return Error{name + ": bad width (1..65536)"};
  if (!NextNumber(bytes, &pos, 1 << 16, &height) || height < 1) return Error{name + ": bad height (1..65536)"};
  if (!NextNumber(bytes, &pos, 255, &maxval) || maxval < 1) return Error{name + ": bad maxval (1..255; 16-bit PGM is not read)"};
  if (pos >= bytes.size() || !IsSpace(bytes[pos])) return Error{name + ": no whitespace byte after maxval"};
  ++pos;
  const std::int64_t pixels = width * height;
  if (static_cast<std::int64_t>(bytes.size() - pos) < pixels) {
    return Error{name + ": " + std::to_string(width) + " x " + std::to_string(height) + " needs " + std::to_string(pixels) +
                 " bytes of pixels, the file has " + std::to_string(bytes.size() - pos)};
  }
  GridImage image;
  image.width = static_cast<int>(width);
  image.height = static_cast<int>(height);
  image.resolution_m = 1.0;
  image.pixels.resize(static_cast<std::size_t>(pixels));
  for (std::int64_t i = 0; i < pixels; ++i) {
    const std::int64_t v = static_cast<unsigned char>(bytes[pos + static_cast<std::size_t>(i)]);
    image.pixels[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >= maxval ? 255 : v * 255 / maxval);
  }
  return image;
}

}  // namespace adit::render
