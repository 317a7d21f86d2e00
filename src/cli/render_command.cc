// `adit render INPUT --out FILE.png`: a picture of a product file.
//   INPUT.ply (cloud or mesh)  an OSMesa 3-D view from a named camera (iso, top, side,
//                              along) or an explicit --eye/--target/--up/--fov
//   INPUT.pgm (P5 map)         the CPU raster of the occupancy grid, --scale pixels per cell
//   DIR --report               report.md in a run's or map's folder (render/report.h) from
//                              what it finds there: trace.jsonl, truth.tum or
//                              trajectory.tum, map.pgm + map.yaml, every *.ply
// Progress (what was read, how long each stage took) goes to stderr; the picture to --out.
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

#include "cli/commands.h"
#include "io/file.h"
#include "io/text_fields.h"
#include "render/map_raster.h"
#include "render/pgm_reader.h"
#include "render/ply_reader.h"
#include "render/png_rgb.h"
#include "render/report.h"
#include "render/view_render.h"

namespace adit::cli {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

int Fail(const std::string& message, int code) {
  std::fprintf(stderr, "adit render: %s\n", message.c_str());
  return code;
}

// "X,Y,Z" into a vector; false unless three finite numbers.
bool ParseVector(const std::string& text, Eigen::Vector3f* v) {
  std::string spaced = text;
  for (char& c : spaced) c = c == ',' ? ' ' : c;
  const std::vector<std::string_view> words = SplitWords(spaced);
  if (words.size() != 3) return false;
  for (int i = 0; i < 3; ++i) {
    double value = 0.0;
    if (!ParseFiniteDouble(words[i], &value)) return false;
    (*v)[i] = static_cast<float>(value);
  }
  return true;
}

Outcome<render::ViewParams> ViewParamsOf(const RenderArgs& args) {
  render::ViewParams params;
  params.width_px = args.width_px;
  params.height_px = args.height_px;
  params.camera_name = args.camera;
  params.point_size_px = args.point_size_px;
  if (args.eye.empty() && args.target.empty()) return params;
  render::Camera camera;
  if (!ParseVector(args.eye, &camera.eye)) return Error{"--eye '" + args.eye + "' is not X,Y,Z"};
  if (!ParseVector(args.target, &camera.target)) return Error{"--target '" + args.target + "' is not X,Y,Z"};
  if (!ParseVector(args.up, &camera.up)) return Error{"--up '" + args.up + "' is not X,Y,Z"};
  camera.fov_y_deg = static_cast<float>(args.fov_deg);
  params.camera = camera;
  return params;
}

Outcome<render::RgbImage> RenderPly(const RenderArgs& args, const std::string& bytes, bool progress) {
  Clock::time_point start = Clock::now();
  Outcome<render::PlyModel> model = render::ParsePly(bytes, args.input);
  if (!model.ok()) return model.error();
  const render::TriangleMesh& mesh = model.value().mesh;
  const bool is_mesh = !mesh.triangles.empty();
  if (progress) {
    std::fprintf(stderr, "adit render: read %zu vertices, %zu triangles in %.2f s; drawing %d x %d ...\n",
                 mesh.vertices.size(), mesh.triangles.size(), SecondsSince(start), args.width_px, args.height_px);
  }
  Outcome<render::ViewParams> params = ViewParamsOf(args);
  if (!params.ok()) return params.error();
  start = Clock::now();
  Outcome<render::View> view = is_mesh ? render::RenderMeshView(mesh, params.value())
                                       : render::RenderCloudView(mesh.vertices, params.value());
  if (!view.ok()) return view.error();
  if (progress) {
    const render::Camera& c = view.value().camera;
    std::fprintf(stderr, "adit render: drew the %s in %.2f s with %s; eye %.2f,%.2f,%.2f target %.2f,%.2f,%.2f fov %.0f\n",
                 is_mesh ? "mesh" : "cloud", SecondsSince(start), view.value().renderer.c_str(), c.eye.x(), c.eye.y(),
                 c.eye.z(), c.target.x(), c.target.y(), c.target.z(), c.fov_y_deg);
  }
  return std::move(view.value().image);
}

Outcome<render::RgbImage> RenderPgm(const RenderArgs& args, const std::string& bytes) {
  Outcome<GridImage> grid = render::ParsePgm(bytes, args.input);
  if (!grid.ok()) return grid.error();
  Outcome<render::MapPicture> picture = render::RasterOccupancy(grid.value(), args.scale);
  if (!picture.ok()) return picture.error();
  return std::move(picture.value().image);
}

// The report of a folder from the files it holds.
int WriteReport(const RenderArgs& args) {
  render::ReportRequest request = render::FindReportInputs(args.input);
  request.view_width_px = args.width_px;
  request.view_height_px = args.height_px;
  const Clock::time_point start = Clock::now();
  if (Status s = render::WriteMissionReport(request)) return Fail(s->message, 1);
  std::printf("adit render: wrote %s/report.md in %.2f s wall\n", args.input.c_str(), SecondsSince(start));
  return 0;
}

}  // namespace

int RunRender(const RenderArgs& args) {
  const Clock::time_point start = Clock::now();
  if (args.report) {
    if (!std::filesystem::is_directory(args.input)) return Fail(args.input + ": --report needs a folder", 2);
    return WriteReport(args);
  }
  if (args.out.empty()) return Fail("--out FILE.png is required (or --report with a folder)", 2);
  Outcome<std::string> bytes = ReadFile(args.input);
  if (!bytes.ok()) return Fail(bytes.error().message, 2);
  const std::string& b = bytes.value();
  Outcome<render::RgbImage> image = Error{""};
  if (b.compare(0, 3, "ply") == 0) {
    image = RenderPly(args, b, !args.quiet);
  } else if (b.compare(0, 2, "P5") == 0) {
    image = RenderPgm(args, b);
  } else {
    return Fail(args.input + ": neither a PLY file (cloud or mesh) nor a binary PGM map", 1);
  }
  if (!image.ok()) return Fail(image.error().message, 1);
  Outcome<std::string> png = render::RgbPngBytes(image.value());
  if (!png.ok()) return Fail(png.error().message, 2);
  if (Status s = WriteFileAtomic(args.out, png.value())) return Fail(s->message, 2);
  std::printf("adit render: wrote %s (%d x %d) in %.2f s wall\n", args.out.c_str(), image.value().width,
              image.value().height, SecondsSince(start));
  return 0;
}

}  // namespace adit::cli
