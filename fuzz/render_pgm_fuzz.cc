// libFuzzer target for the PGM reader (render/pgm_reader.h) and the occupancy raster it
// feeds. Invariants: an Error's message starts with "fuzz.pgm: "; otherwise the image has
// width * height pixels, and its raster at scale 1 is width x height.
// Run: ./fuzz/render_pgm_fuzz -max_total_time=60 fuzz/corpus/render_pgm
#include <cstdint>
#include <string>
#include <string_view>

#include "render/map_raster.h"
#include "render/pgm_reader.h"
#include "text_error_checks.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  adit::Outcome<adit::GridImage> grid = adit::render::ParsePgm(bytes, "fuzz.pgm");
  if (!grid.ok()) {
    if (grid.error().message.rfind("fuzz.pgm: ", 0) != 0) {
      adit::fuzz::Fail("render_pgm_fuzz", "error without the name: " + grid.error().message);
    }
    return 0;
  }
  const adit::GridImage& g = grid.value();
  if (g.pixels.size() != static_cast<std::size_t>(g.width) * g.height) adit::fuzz::Fail("render_pgm_fuzz", "pixel count");
  adit::Outcome<adit::render::MapPicture> picture = adit::render::RasterOccupancy(g, 1);
  if (picture.ok() && (picture.value().image.width != g.width || picture.value().image.height != g.height)) {
    adit::fuzz::Fail("render_pgm_fuzz", "raster size differs from the map");
  }
  return 0;
}
