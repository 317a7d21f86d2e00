// A 3 x 5 pixel bitmap font for chart labels: digits, '.', '-', '+', '%', ' ' and the
// letters a report's axes need (m, s, x, y, C, H). Enough to label axes without a font
// library, and integer-only, so labelled charts stay golden-testable.
#pragma once

#include <string_view>

#include "render/rgb_image.h"

namespace adit::render {

constexpr int kGlyphWidth = 3;
constexpr int kGlyphHeight = 5;

// Draws `text` with its top-left corner at (x, y), each font pixel a scale x scale block,
// one font pixel between glyphs. Characters without a glyph draw as a space.
void DrawText(std::string_view text, int x, int y, int scale, Rgb colour, RgbImage* image);

// Width in pixels DrawText uses for `text`.
int TextWidth(std::string_view text, int scale);

}  // namespace adit::render
