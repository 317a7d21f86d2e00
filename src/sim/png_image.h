// 8-bit PNG reading and writing: the only file of adit that includes png.h. Pixels come
// out as one 8-bit channel per requested layout, rows top to bottom.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "base/error.h"

namespace adit::sim {

struct Image {
  int width = 0;
  int height = 0;
  int channels = 0;                 // 1 (grey) or 4 (RGBA)
  std::vector<std::uint8_t> pixels; // row-major, channels per pixel

  std::uint8_t At(int x, int y, int c = 0) const {
    return pixels[(static_cast<std::size_t>(y) * width + x) * channels + c];
  }
};

// Reads any PNG (palette, grey, RGB(A), 16 bit) converted to `channels` 8-bit channels:
// 1 = grey (alpha dropped), 4 = RGBA. Errors: "FILE: why".
Outcome<Image> ReadPng(const std::string& path, int channels);

// Writes a 1-channel image as a PNG of bit_depth 1 or 8 (1: a pixel is 0 or 255 only).
Status WritePngGrey(const std::string& path, const Image& image, int bit_depth);

}  // namespace adit::sim
