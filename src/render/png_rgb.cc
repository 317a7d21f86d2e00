#include "render/png_rgb.h"

#include <png.h>

#include <csetjmp>

namespace adit::render {
namespace {

void AppendPngData(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::string*>(png_get_io_ptr(png));
  out->append(reinterpret_cast<const char*>(data), length);
}

void FlushNothing(png_structp) {}

}  // namespace

Outcome<std::string> RgbPngBytes(const RgbImage& image) {
  if (image.width <= 0 || image.height <= 0) return Error{"png: the picture is empty"};
  if (image.rgb.size() != static_cast<std::size_t>(image.width) * image.height * 3) {
    return Error{"png: pixel buffer does not match width x height x 3"};
  }
  std::string out;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (png == nullptr) return Error{"png: cannot create the write struct"};
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_write_struct(&png, nullptr);
    return Error{"png: cannot create the info struct"};
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return Error{"png: libpng failed while encoding"};
  }
  png_set_write_fn(png, &out, AppendPngData, FlushNothing);
  png_set_compression_level(png, 6);
  png_set_IHDR(png, info, image.width, image.height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < image.height; ++y) {
    png_write_row(png, const_cast<png_bytep>(image.rgb.data() + image.Offset(0, y)));
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return out;
}

}  // namespace adit::render
