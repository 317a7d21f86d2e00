// Output formats of `adit map`: a trajectory in TUM form, an occupancy grid as a PGM image
// with a ROS map_server YAML, and a PNG picture of the grid. Pure functions from values to
// bytes (files are written by the caller with io/file.h), so tests compare bytes.
//
// TUM (vision.in.tum.de/data/datasets/rgbd-dataset/file_formats; read by the evo tool): one
// pose per line, `t x y z qx qy qz qw`, t in seconds. Here t is written from the integer
// microseconds as `seconds.micros` (six digits, exact: no rounding through a double), so a
// relations file's stamps find their poses exactly; x, y and the quaternion in shortest
// round-trip form; z = 0 and the rotation is about z only: q = (0, 0, sin(yaw/2), cos(yaw/2)).
//
// PGM (netpbm P5, 8 bits): header "P5\n# comment\nW H\n255\n", then rows from the top of the
// map (largest y) down, as map_server expects. map_server YAML: image, resolution, origin
// (x, y, yaw of the lower-left pixel's corner), negate, occupied_thresh, free_thresh.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "base/error.h"
#include "base/pose2.h"
#include "base/time.h"

namespace adit {

// One pose of a trajectory at its own time.
struct StampedPose {
  TimeUs time_us = 0;
  Pose2 T_map_base;
};

// The trajectory as TUM text, one line per pose, in the given order.
std::string TumText(const std::vector<StampedPose>& trajectory);

// Parses TUM text (x, y and the yaw of the quaternion; z and the tilt are ignored). Lines that
// are blank or start with '#' are skipped; anything else malformed is "NAME:LINE: why".
Outcome<std::vector<StampedPose>> ParseTum(std::string_view text, const std::string& name);

// An 8-bit grey image of a map: pixel (row 0, col 0) is the top-left corner, i.e. the cell
// at the largest y and smallest x. ROS convention: 254 free, 0 occupied, 205 unknown.
struct GridImage {
  int width = 0;
  int height = 0;
  double resolution_m = 0.05;        // cell edge
  double origin_x_m = 0.0;           // map-frame corner of the bottom-left cell
  double origin_y_m = 0.0;
  std::vector<std::uint8_t> pixels;  // width * height, row-major from the top row
};

constexpr std::uint8_t kPixelFree = 254;
constexpr std::uint8_t kPixelOccupied = 0;
constexpr std::uint8_t kPixelUnknown = 205;

// P5 PGM bytes of the image.
std::string PgmBytes(const GridImage& image);

// map_server YAML naming `image_file` (a name relative to the YAML's folder).
// occupied_thresh 0.65 and free_thresh 0.196 are map_server's documented defaults, and with
// negate 0 they read our 0 / 254 / 205 back as occupied / free / unknown.
std::string MapServerYaml(const GridImage& image, const std::string& image_file);

// PNG bytes (8-bit grey, no interlace, zlib level 6, no time chunk so the bytes are
// deterministic). An error only if libpng fails.
Outcome<std::string> PngBytes(const GridImage& image);

}  // namespace adit
