#include "io/map_writers.h"

#include <png.h>

#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <string>
#include <vector>

#include "base/check.h"
#include "io/json_writer.h"
#include "io/text_fields.h"

namespace adit {
namespace {

// Seconds from integer microseconds, exactly: "-1.000005" style, never through a double.
void AppendSeconds(TimeUs time_us, std::string* out) {
  if (time_us < 0) {
    out->push_back('-');
    time_us = -time_us;
  }
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%lld.%06lld", static_cast<long long>(time_us / kUsPerSecond),
                static_cast<long long>(time_us % kUsPerSecond));
  out->append(buffer);
}

void AppendNumberThenSpace(double value, std::string* out) {
  AppendJsonNumber(value, out);
  out->push_back(' ');
}

void AppendPngData(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::string*>(png_get_io_ptr(png));
  out->append(reinterpret_cast<const char*>(data), length);
}

void FlushNothing(png_structp) {}

}  // namespace

std::string TumText(const std::vector<StampedPose>& trajectory) {
  std::string out;
  out.reserve(trajectory.size() * 64);
  for (const StampedPose& pose : trajectory) {
    AppendSeconds(pose.time_us, &out);
    out.push_back(' ');
    AppendNumberThenSpace(pose.T_map_base.x_m, &out);
    AppendNumberThenSpace(pose.T_map_base.y_m, &out);
    out.append("0 0 0 ");
    AppendNumberThenSpace(std::sin(0.5 * pose.T_map_base.yaw_rad), &out);
    AppendJsonNumber(std::cos(0.5 * pose.T_map_base.yaw_rad), &out);
    out.push_back('\n');
  }
  return out;
}

namespace {
constexpr double kTumStampSecondsMax = 9e9;
}  // namespace

Outcome<std::vector<StampedPose>> ParseTum(std::string_view text, const std::string& name) {
  std::vector<StampedPose> trajectory;
  std::int64_t line_number = 0;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = text.substr(start, end - start);
    start = end + 1;
    ++line_number;
    const std::vector<std::string_view> words = SplitWords(line);
    if (words.empty() || words[0][0] == '#') continue;
    const std::string where = name + ":" + std::to_string(line_number) + ": ";
    if (words.size() != 8) return Error{where + "expected 8 fields (t x y z qx qy qz qw), got " + std::to_string(words.size())};
    double v[8];
    for (int i = 0; i < 8; ++i) {
      if (!ParseFiniteDouble(words[i], &v[i])) return Error{where + "field " + std::to_string(i + 1) + " is not a finite number"};
    }
    // Microseconds well inside an int64 (llround of anything larger is unspecified): |t| <= 9e9 s.
    if (!(std::abs(v[0]) <= kTumStampSecondsMax)) return Error{where + "time stamp " + std::string(words[0]) + " s is out of range (|t| <= 9e9 s)"};
    // Yaw of the quaternion (ZYX Euler), valid for any tilt; for a planar pose exact.
    const double qx = v[4], qy = v[5], qz = v[6], qw = v[7];
    const double yaw_rad = std::atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz));
    // Finite fields can still overflow here (1e200 * 1e200 - ...): no yaw, not a pose.
    if (!std::isfinite(yaw_rad)) return Error{where + "the quaternion (fields 5-8) gives no finite yaw"};
    trajectory.push_back({SecondsToUs(v[0]), Pose2{v[1], v[2], yaw_rad}});
  }
  return trajectory;
}

std::string PgmBytes(const GridImage& image) {
  ADIT_CHECK(image.width > 0 && image.height > 0);
  ADIT_CHECK(image.pixels.size() == static_cast<std::size_t>(image.width) * image.height);
  std::string out = "P5\n# adit occupancy grid\n" + std::to_string(image.width) + " " +
                    std::to_string(image.height) + "\n255\n";
  out.append(reinterpret_cast<const char*>(image.pixels.data()), image.pixels.size());
  return out;
}

std::string MapServerYaml(const GridImage& image, const std::string& image_file) {
  std::string out = "image: " + image_file + "\nresolution: ";
  AppendJsonNumber(image.resolution_m, &out);
  out += "\norigin: [";
  AppendJsonNumber(image.origin_x_m, &out);
  out += ", ";
  AppendJsonNumber(image.origin_y_m, &out);
  out += ", 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  return out;
}

Outcome<std::string> PngBytes(const GridImage& image) {
  ADIT_CHECK(image.width > 0 && image.height > 0);
  ADIT_CHECK(image.pixels.size() == static_cast<std::size_t>(image.width) * image.height);
  std::string out;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (png == nullptr) return Error{"png: cannot create the write struct"};
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_write_struct(&png, nullptr);
    return Error{"png: cannot create the info struct"};
  }
  // libpng reports errors by longjmp; nothing with a destructor lives between here and the
  // calls below except `out` and `rows`, which are declared before.
  std::vector<png_bytep> rows(image.height);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return Error{"png: libpng failed while encoding"};
  }
  png_set_write_fn(png, &out, AppendPngData, FlushNothing);
  png_set_compression_level(png, 6);
  png_set_IHDR(png, info, image.width, image.height, 8, PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  for (int r = 0; r < image.height; ++r) {
    rows[r] = const_cast<png_bytep>(image.pixels.data() + static_cast<std::size_t>(r) * image.width);
  }
  png_set_rows(png, info, rows.data());
  png_write_png(png, info, PNG_TRANSFORM_IDENTITY, nullptr);
  png_destroy_write_struct(&png, &info);
  return out;
}

}  // namespace adit
