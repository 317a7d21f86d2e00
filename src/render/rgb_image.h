// An 8-bit RGB picture in memory, rows from the top: what every renderer here produces and
// png_rgb.h writes. Plain bytes, so two pictures are equal exactly when their bytes are.
#pragma once

#include <cstdint>
#include <vector>

namespace adit::render {

struct Rgb {
  std::uint8_t r = 0;
  std::uint8_t g = 0;
  std::uint8_t b = 0;
  bool operator==(const Rgb& o) const { return r == o.r && g == o.g && b == o.b; }
  bool operator!=(const Rgb& o) const { return !(*this == o); }
};

struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  // width * height * 3, row-major from the top row

  RgbImage() = default;
  RgbImage(int w, int h, Rgb fill) : width(w), height(h), rgb(static_cast<std::size_t>(w) * h * 3) {
    for (std::size_t i = 0; i < rgb.size(); i += 3) {
      rgb[i] = fill.r;
      rgb[i + 1] = fill.g;
      rgb[i + 2] = fill.b;
    }
  }
  bool Contains(int x, int y) const { return x >= 0 && y >= 0 && x < width && y < height; }
  std::size_t Offset(int x, int y) const { return (static_cast<std::size_t>(y) * width + x) * 3; }
  Rgb At(int x, int y) const {
    const std::size_t i = Offset(x, y);
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
  // Out-of-picture pixels are dropped: overlays may run off the edge.
  void Set(int x, int y, Rgb c) {
    if (!Contains(x, y)) return;
    const std::size_t i = Offset(x, y);
    rgb[i] = c.r;
    rgb[i + 1] = c.g;
    rgb[i + 2] = c.b;
  }
};

}  // namespace adit::render
