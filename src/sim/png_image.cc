#include "sim/png_image.h"

#include <png.h>

#include <cstdio>
#include <memory>

namespace adit::sim {
namespace {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

// libpng reports errors through longjmp; the error text is kept here for the message.
struct ErrorSink {
  std::string text;
};

void OnError(png_structp png, png_const_charp message) {
  auto* sink = static_cast<ErrorSink*>(png_get_error_ptr(png));
  sink->text = message;
  png_longjmp(png, 1);
}

void OnWarning(png_structp, png_const_charp) {}  // warnings never reach the user of a fixture

// The functions that call setjmp touch only plain values and pointers, so a longjmp out
// of libpng can clobber nothing (g++ -Wclobbered).
bool ReadHeader(png_structp png, png_infop info, std::FILE* file, int channels, int* width, int* height) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_init_io(png, file);
  png_set_sig_bytes(png, 8);
  png_read_info(png, info);
  const png_byte color = png_get_color_type(png, info);
  if (png_get_bit_depth(png, info) == 16) png_set_strip_16(png);
  if (color == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if ((color & PNG_COLOR_MASK_COLOR) == 0 && png_get_bit_depth(png, info) < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (png_get_valid(png, info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png);
  const bool has_color = (color & PNG_COLOR_MASK_COLOR) != 0 || color == PNG_COLOR_TYPE_PALETTE;
  if (channels == 1) {
    if (has_color) png_set_rgb_to_gray_fixed(png, 1, -1, -1);
    png_set_strip_alpha(png);
  } else {
    if (!has_color) png_set_gray_to_rgb(png);
    png_set_add_alpha(png, 0xFF, PNG_FILLER_AFTER);
  }
  png_read_update_info(png, info);
  *width = static_cast<int>(png_get_image_width(png, info));
  *height = static_cast<int>(png_get_image_height(png, info));
  return static_cast<int>(png_get_channels(png, info)) == channels;
}

bool ReadRows(png_structp png, png_infop info, std::uint8_t* data, std::size_t stride, int height) {
  if (setjmp(png_jmpbuf(png))) return false;
  for (int y = 0; y < height; ++y) png_read_row(png, data + static_cast<std::size_t>(y) * stride, nullptr);
  png_read_end(png, nullptr);
  return true;
}

bool WriteRows(png_structp png, png_infop info, std::FILE* file, const std::uint8_t* packed, std::size_t stride,
               int width, int height, int bit_depth) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_init_io(png, file);
  png_set_IHDR(png, info, width, height, bit_depth, PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, 9);
  png_write_info(png, info);
  for (int y = 0; y < height; ++y) png_write_row(png, packed + static_cast<std::size_t>(y) * stride);
  png_write_end(png, nullptr);
  return true;
}

}  // namespace

Outcome<Image> ReadPng(const std::string& path, int channels) {
  FilePtr file(std::fopen(path.c_str(), "rb"));
  if (!file) return Error{path + ": cannot open"};
  unsigned char signature[8];
  if (std::fread(signature, 1, 8, file.get()) != 8 || png_sig_cmp(signature, 0, 8) != 0) {
    return Error{path + ": not a PNG file (bad signature)"};
  }
  ErrorSink sink;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &sink, OnError, OnWarning);
  png_infop info = png_create_info_struct(png);
  Image image;
  image.channels = channels;
  bool ok = ReadHeader(png, info, file.get(), channels, &image.width, &image.height);
  if (ok) {
    image.pixels.resize(static_cast<std::size_t>(image.width) * image.height * channels);
    ok = ReadRows(png, info, image.pixels.data(), static_cast<std::size_t>(image.width) * channels, image.height);
  }
  png_destroy_read_struct(&png, &info, nullptr);
  if (!ok) {
    return Error{path + ": cannot decode PNG: " + (sink.text.empty() ? "cannot convert to " + std::to_string(channels) + " channels" : sink.text)};
  }
  return image;
}

Status WritePngGrey(const std::string& path, const Image& image, int bit_depth) {
  if (image.channels != 1 || (bit_depth != 1 && bit_depth != 8)) return Error{path + ": bad image layout"};
  const std::size_t stride = (static_cast<std::size_t>(image.width) * bit_depth + 7) / 8;
  std::vector<std::uint8_t> packed(stride * image.height, 0);
  for (int y = 0; y < image.height; ++y) {
    std::uint8_t* row = &packed[stride * y];
    for (int x = 0; x < image.width; ++x) {
      const std::uint8_t v = image.At(x, y);
      if (bit_depth == 8) row[x] = v;
      else if (v != 0) row[x / 8] |= static_cast<std::uint8_t>(0x80 >> (x % 8));
    }
  }
  const std::string tmp = path + ".tmp";
  FilePtr file(std::fopen(tmp.c_str(), "wb"));
  if (!file) return Error{tmp + ": cannot create"};
  ErrorSink sink;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &sink, OnError, OnWarning);
  png_infop info = png_create_info_struct(png);
  const bool ok = WriteRows(png, info, file.get(), packed.data(), stride, image.width, image.height, bit_depth);
  png_destroy_write_struct(&png, &info);
  file.reset();
  if (!ok) return Error{path + ": cannot encode PNG: " + sink.text};
  if (std::rename(tmp.c_str(), path.c_str()) != 0) return Error{path + ": rename failed"};
  return std::nullopt;
}

}  // namespace adit::sim
