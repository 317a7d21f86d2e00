// WriteMissionReport and HashFolder (report.h): the file side of the report.
#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string_view>
#include <vector>

#include "io/file.h"
#include "io/text_fields.h"
#include "render/pgm_reader.h"
#include "render/ply_reader.h"
#include "render/png_rgb.h"
#include "render/report.h"
#include "render/sha256.h"
#include "render/view_render.h"

namespace adit::render {
namespace {

namespace fs = std::filesystem;

// resolution and origin of a map_server YAML ("resolution: 0.05", "origin: [x, y, yaw]").
Status ReadMapYaml(const std::string& text, const std::string& name, GridImage* map) {
  bool have_resolution = false, have_origin = false;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(start, end - start);
    start = end + 1;
    std::replace(line.begin(), line.end(), '[', ' ');
    std::replace(line.begin(), line.end(), ']', ' ');
    std::replace(line.begin(), line.end(), ',', ' ');
    const std::vector<std::string_view> w = SplitWords(line);
    if (w.size() == 2 && w[0] == "resolution:") have_resolution = ParseFiniteDouble(w[1], &map->resolution_m);
    if (w.size() >= 3 && w[0] == "origin:") {
      have_origin = ParseFiniteDouble(w[1], &map->origin_x_m) && ParseFiniteDouble(w[2], &map->origin_y_m);
    }
  }
  if (!have_resolution || !(map->resolution_m > 0)) return Error{name + ": no positive 'resolution:'"};
  if (!have_origin) return Error{name + ": no 'origin: [x, y, yaw]'"};
  return std::nullopt;
}

Outcome<GridImage> LoadMap(const ReportRequest& r) {
  Outcome<std::string> pgm = ReadFile(r.out_dir + "/" + r.map_pgm);
  if (!pgm.ok()) return pgm.error();
  Outcome<GridImage> map = ParsePgm(pgm.value(), r.map_pgm);
  if (!map.ok() || r.map_yaml.empty()) return map;
  Outcome<std::string> yaml = ReadFile(r.out_dir + "/" + r.map_yaml);
  if (!yaml.ok()) return yaml.error();
  if (Status s = ReadMapYaml(yaml.value(), r.map_yaml, &map.value())) return *s;
  return map;
}

std::string Stem(const std::string& file) {
  const std::string base = fs::path(file).filename().string();
  return base.substr(0, base.rfind('.'));
}

// A 3-D view of one PLY as a picture in the folder, or a sentence saying why there is none.
Outcome<ReportPicture> ViewOf(const ReportRequest& r, const std::string& ply) {
  const std::string picture = "report_view_" + Stem(ply) + ".png";
  Outcome<std::string> bytes = ReadFile(r.out_dir + "/" + ply);
  if (!bytes.ok()) return bytes.error();
  Outcome<PlyModel> model = ParsePly(bytes.value(), ply);
  ViewParams params;
  params.width_px = r.view_width_px;
  params.height_px = r.view_height_px;
  if (!model.ok()) return ReportPicture{"", "No 3-D view of " + ply + ": " + model.error().message};
  const TriangleMesh& mesh = model.value().mesh;
  Outcome<View> view = mesh.triangles.empty() ? RenderCloudView(mesh.vertices, params) : RenderMeshView(mesh, params);
  if (!view.ok()) return ReportPicture{"", "No 3-D view of " + ply + ": " + view.error().message};
  Outcome<std::string> png = RgbPngBytes(view.value().image);
  if (!png.ok()) return png.error();
  if (Status s = WriteFileAtomic(r.out_dir + "/" + picture, png.value())) return *s;
  const std::string what = mesh.triangles.empty() ? std::to_string(mesh.vertices.size()) + " points"
                                                  : std::to_string(mesh.triangles.size()) + " triangles";
  return ReportPicture{picture, ply + " (" + what + ") from the iso camera, depth-shaded (near bright, far dark); "
                                "drawn by OSMesa: a picture, not a golden file."};
}

bool Exists(const std::string& dir, const std::string& name) { return fs::is_regular_file(dir + "/" + name); }

}  // namespace

ReportRequest FindReportInputs(const std::string& dir) {
  ReportRequest request;
  request.out_dir = dir;
  const fs::path normal = fs::path(dir).lexically_normal();
  request.title = normal.filename().empty() ? normal.parent_path().filename().string() : normal.filename().string();
  if (Exists(dir, "trace.jsonl")) request.trace_file = "trace.jsonl";
  if (Exists(dir, "truth.tum")) {
    request.trajectory_file = "truth.tum";
    request.trajectory_label = "truth";
  } else if (Exists(dir, "trajectory.tum")) {
    request.trajectory_file = "trajectory.tum";
  }
  if (Exists(dir, "map.pgm")) {
    request.map_pgm = "map.pgm";
    if (Exists(dir, "map.yaml")) request.map_yaml = "map.yaml";
  }
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->is_regular_file(ec) && it->path().extension() == ".ply") request.ply_files.push_back(it->path().filename().string());
  }
  std::sort(request.ply_files.begin(), request.ply_files.end());
  return request;
}

namespace {

// Size and SHA-256 of one file, read 1 MiB at a time: the Mathies frame log is 292 MB, and
// read whole it was copied and page-faulted into memory only to be hashed.
Status HashFile(const std::string& path, ProductFile* file) {
  std::FILE* in = std::fopen(path.c_str(), "rb");
  if (in == nullptr) return Error{path + ": cannot open: " + std::strerror(errno)};
  Sha256 sha;
  std::vector<char> buffer(1 << 20);
  std::int64_t bytes = 0;
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), in)) > 0) {
    sha.Update(std::string_view(buffer.data(), n));
    bytes += static_cast<std::int64_t>(n);
  }
  const bool failed = std::ferror(in) != 0;
  std::fclose(in);
  if (failed) return Error{path + ": read failed"};
  file->bytes = bytes;
  file->sha256 = sha.HexDigest();
  return std::nullopt;
}

}  // namespace

Outcome<std::vector<ProductFile>> HashFolder(const std::string& dir, const std::vector<std::string>& skip) {
  std::vector<ProductFile> files;
  std::error_code ec;
  fs::recursive_directory_iterator it(dir, ec), end;
  if (ec) return Error{dir + ": cannot list: " + ec.message()};
  for (; it != end; it.increment(ec)) {
    if (ec) return Error{dir + ": cannot list: " + ec.message()};
    if (!it->is_regular_file(ec)) continue;
    const std::string name = fs::relative(it->path(), dir, ec).generic_string();
    if (std::find(skip.begin(), skip.end(), name) != skip.end()) continue;
    files.push_back({name, 0, ""});
  }
  std::sort(files.begin(), files.end(), [](const ProductFile& a, const ProductFile& b) { return a.name < b.name; });
  for (ProductFile& f : files) {
    if (Status st = HashFile(dir + "/" + f.name, &f)) return *st;
  }
  return files;
}

Status WriteMissionReport(const ReportRequest& r) {
  ReportInputs in;
  in.title = r.title;
  in.trajectory_label = r.trajectory_label;
  if (!r.trace_file.empty()) {
    Outcome<std::string> trace = ReadFile(r.out_dir + "/" + r.trace_file);
    if (!trace.ok()) return trace.error();
    Outcome<TraceDigest> digest = DigestTrace(trace.value(), r.trace_file);
    if (!digest.ok()) return digest.error();
    in.trace = std::move(digest.value());
  }
  if (!r.trajectory_file.empty()) {
    Outcome<std::string> tum = ReadFile(r.out_dir + "/" + r.trajectory_file);
    if (!tum.ok()) return tum.error();
    Outcome<std::vector<StampedPose>> trajectory = ParseTum(tum.value(), r.trajectory_file);
    if (!trajectory.ok()) return trajectory.error();
    in.trajectory = std::move(trajectory.value());
  }
  if (!r.map_pgm.empty()) {
    Outcome<GridImage> map = LoadMap(r);
    if (!map.ok()) return map.error();
    in.map = std::move(map.value());
  }
  for (const std::string& ply : r.ply_files) {
    Outcome<ReportPicture> picture = ViewOf(r, ply);
    if (!picture.ok()) return picture.error();
    in.pictures.push_back(picture.value());
  }
  // Pictures first, so the product list hashes them too; report.md is written last.
  Outcome<ReportFiles> draft = BuildReport(in);
  if (!draft.ok()) return draft.error();
  for (const auto& [name, bytes] : draft.value().pictures) {
    if (Status s = WriteFileAtomic(r.out_dir + "/" + name, bytes)) return s;
  }
  Outcome<std::vector<ProductFile>> products = HashFolder(r.out_dir, {"report.md"});
  if (!products.ok()) return products.error();
  in.products = std::move(products.value());
  Outcome<ReportFiles> report = BuildReport(in);
  if (!report.ok()) return report.error();
  return WriteFileAtomic(r.out_dir + "/report.md", report.value().markdown);
}

}  // namespace adit::render
