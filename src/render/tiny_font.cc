#include "render/tiny_font.h"

#include <cstdint>

namespace adit::render {
namespace {

// Five rows of three bits each, most significant bit on the left.
struct Glyph {
  char c;
  std::uint8_t rows[kGlyphHeight];
};

constexpr Glyph kGlyphs[] = {
    {'0', {7, 5, 5, 5, 7}}, {'1', {2, 6, 2, 2, 7}}, {'2', {7, 1, 7, 4, 7}}, {'3', {7, 1, 7, 1, 7}},
    {'4', {5, 5, 7, 1, 1}}, {'5', {7, 4, 7, 1, 7}}, {'6', {7, 4, 7, 5, 7}}, {'7', {7, 1, 1, 1, 1}},
    {'8', {7, 5, 7, 5, 7}}, {'9', {7, 5, 7, 1, 7}}, {'.', {0, 0, 0, 0, 2}}, {'-', {0, 0, 7, 0, 0}},
    {'+', {0, 2, 7, 2, 0}}, {'%', {5, 1, 2, 4, 5}}, {'m', {0, 0, 7, 7, 5}}, {'s', {0, 3, 6, 1, 6}},
    {'x', {0, 5, 2, 2, 5}}, {'y', {5, 5, 3, 1, 6}}, {'C', {7, 4, 4, 4, 7}}, {'H', {5, 5, 7, 5, 5}},
};

const Glyph* Find(char c) {
  for (const Glyph& g : kGlyphs) {
    if (g.c == c) return &g;
  }
  return nullptr;
}

}  // namespace

int TextWidth(std::string_view text, int scale) {
  if (text.empty()) return 0;
  return static_cast<int>(text.size()) * (kGlyphWidth + 1) * scale - scale;
}

void DrawText(std::string_view text, int x, int y, int scale, Rgb colour, RgbImage* image) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    const Glyph* glyph = Find(text[i]);
    if (glyph == nullptr) continue;
    const int x0 = x + static_cast<int>(i) * (kGlyphWidth + 1) * scale;
    for (int row = 0; row < kGlyphHeight; ++row) {
      for (int col = 0; col < kGlyphWidth; ++col) {
        if (((glyph->rows[row] >> (kGlyphWidth - 1 - col)) & 1) == 0) continue;
        for (int dy = 0; dy < scale; ++dy) {
          for (int dx = 0; dx < scale; ++dx) image->Set(x0 + col * scale + dx, y + row * scale + dy, colour);
        }
      }
    }
  }
}

}  // namespace adit::render
