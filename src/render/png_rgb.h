// PNG bytes of an RGB picture. io/map_writers.h writes grey only; the pictures here need
// colour. Same settings as io's grey writer: 8 bits, no interlace, zlib level 6, no time
// chunk, so the same pixels give the same bytes (with the same zlib).
#pragma once

#include <string>

#include "base/error.h"
#include "render/rgb_image.h"

namespace adit::render {

// An error when the picture is empty or libpng fails.
Outcome<std::string> RgbPngBytes(const RgbImage& image);

}  // namespace adit::render
