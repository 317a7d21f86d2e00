#include "render/view_render.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace adit::render {
namespace {

constexpr Rgb kLow{70, 120, 205};    // points at the bottom of the box
constexpr Rgb kHigh{236, 214, 160};  // and at the top
constexpr Rgb kRock{214, 196, 168};  // mesh faces
constexpr float kFarBrightness = 0.3f;

// The depth factor of step 3: 1 near, kFarBrightness far.
struct DepthShade {
  Eigen::Vector3f eye, forward;
  float near_m, inv_span;
  float At(const Eigen::Vector3f& p) const {
    const float t = std::clamp(((p - eye).dot(forward) - near_m) * inv_span, 0.0f, 1.0f);
    return 1.0f - (1.0f - kFarBrightness) * t;
  }
};

DepthShade ShadeFor(const Camera& camera, const Bounds& bounds) {
  const Eigen::Vector3f forward = (camera.target - camera.eye).normalized();
  float lo = INFINITY, hi = -INFINITY;
  for (const Eigen::Vector3f& c : bounds.Corners()) {
    const float z = (c - camera.eye).dot(forward);
    lo = std::min(lo, z);
    hi = std::max(hi, z);
  }
  lo = std::max(lo, 0.0f);
  return DepthShade{camera.eye, forward, lo, hi > lo ? 1.0f / (hi - lo) : 0.0f};
}

std::uint8_t Scale(std::uint8_t c, float factor) { return static_cast<std::uint8_t>(std::lround(c * factor)); }

void PushColour(Rgb c, float factor, std::vector<std::uint8_t>* rgb) {
  rgb->push_back(Scale(c.r, factor));
  rgb->push_back(Scale(c.g, factor));
  rgb->push_back(Scale(c.b, factor));
}

void PushPosition(const Eigen::Vector3f& p, const Eigen::Vector3f& shift, std::vector<float>* xyz) {
  xyz->push_back(p.x() - shift.x());
  xyz->push_back(p.y() - shift.y());
  xyz->push_back(p.z() - shift.z());
}

Outcome<Camera> ChooseCamera(const ViewParams& params, const Bounds& bounds, const Points3f* points) {
  if (params.width_px < 1 || params.height_px < 1) return Error{"view: picture size must be positive"};
  const float aspect = static_cast<float>(params.width_px) / static_cast<float>(params.height_px);
  Outcome<Camera> camera = params.camera ? Outcome<Camera>(*params.camera) : NamedCamera(params.camera_name, bounds, aspect, points);
  if (!camera.ok()) return camera;
  if (Status s = CheckCamera(camera.value())) return *s;
  return camera;
}

// Steps 2 and 4 for prepared arrays (positions already shifted by `shift`).
Outcome<View> Draw(const ViewParams& params, const Camera& camera, const Bounds& bounds, const Eigen::Vector3f& shift,
                   const DrawArrays& arrays) {
  Outcome<std::unique_ptr<OsmesaContext>> context = OsmesaContext::Create(params.width_px, params.height_px);
  if (!context.ok()) return context.error();
  const Camera shifted{camera.eye - shift, camera.target - shift, camera.up, camera.fov_y_deg};
  const Bounds shifted_bounds{bounds.min - shift, bounds.max - shift};
  const DepthRange depth = DepthRangeOf(shifted, shifted_bounds);
  const float aspect = static_cast<float>(params.width_px) / static_cast<float>(params.height_px);
  Outcome<RgbImage> image = context.value()->Draw(ProjectionMatrix(camera.fov_y_deg, aspect, depth.near_m, depth.far_m),
                                                  ViewMatrix(shifted), {arrays}, kViewBackground);
  if (!image.ok()) return image.error();
  return View{std::move(image.value()), camera, bounds, context.value()->RendererName()};
}

}  // namespace

std::vector<std::uint8_t> CloudColours(const Points3f& points, const Bounds& bounds, const Camera& camera) {
  const DepthShade shade = ShadeFor(camera, bounds);
  const float z0 = bounds.min.z(), dz = bounds.max.z() - bounds.min.z();
  const std::int64_t den = 1024;
  std::vector<std::uint8_t> rgb;
  rgb.reserve(points.size() * 3);
  for (const Eigen::Vector3f& p : points) {
    const std::int64_t level = dz > 0.0f ? static_cast<std::int64_t>((p.z() - z0) / dz * den) : 0;
    const std::int64_t num = std::clamp<std::int64_t>(level, 0, den);
    const Rgb base{static_cast<std::uint8_t>(kLow.r + (kHigh.r - kLow.r) * num / den),
                   static_cast<std::uint8_t>(kLow.g + (kHigh.g - kLow.g) * num / den),
                   static_cast<std::uint8_t>(kLow.b + (kHigh.b - kLow.b) * num / den)};
    PushColour(base, shade.At(p), &rgb);
  }
  return rgb;
}

Outcome<View> RenderCloudView(const Points3f& points, const ViewParams& params) {
  Outcome<Bounds> bounds = CloudBounds(points, "view");
  if (!bounds.ok()) return bounds.error();
  Outcome<Camera> camera = ChooseCamera(params, bounds.value(), &points);
  if (!camera.ok()) return camera.error();
  const Eigen::Vector3f shift = bounds.value().Center();
  std::vector<float> xyz;
  xyz.reserve(points.size() * 3);
  for (const Eigen::Vector3f& p : points) PushPosition(p, shift, &xyz);
  const std::vector<std::uint8_t> rgb = CloudColours(points, bounds.value(), camera.value());
  return Draw(params, camera.value(), bounds.value(), shift, DrawArrays{Primitive::kPoints, &xyz, &rgb, params.point_size_px});
}

Outcome<View> RenderMeshView(const TriangleMesh& mesh, const ViewParams& params) {
  Outcome<Bounds> bounds = MeshBounds(mesh, "view");
  if (!bounds.ok()) return bounds.error();
  Outcome<Camera> camera = ChooseCamera(params, bounds.value(), &mesh.vertices);
  if (!camera.ok()) return camera.error();
  const Eigen::Vector3f shift = bounds.value().Center();
  const DepthShade shade = ShadeFor(camera.value(), bounds.value());
  std::vector<float> xyz;
  std::vector<std::uint8_t> rgb;
  xyz.reserve(mesh.triangles.size() * 9);
  rgb.reserve(mesh.triangles.size() * 9);
  for (const std::array<std::uint32_t, 3>& t : mesh.triangles) {
    const Eigen::Vector3f& a = mesh.vertices[t[0]];
    const Eigen::Vector3f& b = mesh.vertices[t[1]];
    const Eigen::Vector3f& c = mesh.vertices[t[2]];
    const Eigen::Vector3f centre = (a + b + c) / 3.0f;
    const Eigen::Vector3f normal = (b - a).cross(c - a);
    const Eigen::Vector3f to_eye = camera.value().eye - centre;
    const float n = normal.norm() * to_eye.norm();
    const float headlight = n > 0.0f ? std::abs(normal.dot(to_eye)) / n : 0.0f;
    const float factor = (0.25f + 0.75f * headlight) * shade.At(centre);
    for (const Eigen::Vector3f* v : {&a, &b, &c}) {
      PushPosition(*v, shift, &xyz);
      PushColour(kRock, factor, &rgb);
    }
  }
  return Draw(params, camera.value(), bounds.value(), shift, DrawArrays{Primitive::kTriangles, &xyz, &rgb, 1.0f});
}

}  // namespace adit::render
