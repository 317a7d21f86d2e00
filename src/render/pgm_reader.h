// Reads an 8-bit binary PGM (netpbm P5: "P5", width, height, maxval <= 255, separated by
// whitespace and '#' comments, one whitespace byte, then width * height bytes from the top
// row) into a GridImage -- the map.pgm `adit map` and ROS map_server write -- so `adit render`
// can draw it. Values are scaled to 0..255 when maxval < 255. The map's resolution and
// origin are not in a PGM: they are 1 m and (0, 0) unless the caller sets them.
#pragma once

#include <string>
#include <string_view>

#include "base/error.h"
#include "io/map_writers.h"

namespace adit::render {

Outcome<GridImage> ParsePgm(std::string_view bytes, const std::string& name);

}  // namespace adit::render
