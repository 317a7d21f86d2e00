#include "render/camera.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace adit::render {
namespace {

constexpr float kPi = 3.14159265358979f;
constexpr float kFitMargin = 1.04f;  // a few pixels of background around the fitted box

float Radians(float deg) { return deg * kPi / 180.0f; }

// A box with no extent (one point) would give a camera on its target.
Bounds Padded(const Bounds& b) {
  const float size = b.Extent().maxCoeff();
  const float pad = size > 1e-6f ? 0.0f : 0.5f;
  return Bounds{b.min - Eigen::Vector3f::Constant(pad), b.max + Eigen::Vector3f::Constant(pad)};
}

// The camera looking along `forward` at the box centre from the nearest distance at which
// every corner of the box is inside the field of view.
Camera Fit(const Bounds& b, const Eigen::Vector3f& forward, const Eigen::Vector3f& up, float fov_y_deg, float aspect) {
  const Eigen::Vector3f d = forward.normalized();
  const Eigen::Vector3f r = d.cross(up).normalized();
  const Eigen::Vector3f u = r.cross(d);
  const float tan_y = std::tan(0.5f * Radians(fov_y_deg)), tan_x = tan_y * aspect;
  const Eigen::Vector3f c = b.Center();
  float dist = 1e-3f;
  for (const Eigen::Vector3f& corner : b.Corners()) {
    const Eigen::Vector3f q = corner - c;
    const float zf = q.dot(d);
    dist = std::max({dist, std::abs(q.dot(r)) * kFitMargin / tan_x - zf, std::abs(q.dot(u)) * kFitMargin / tan_y - zf,
                     -zf + 1e-3f});
  }
  return Camera{c - dist * d, c, up, fov_y_deg};
}

bool Finite(const Eigen::Vector3f& v) { return v.allFinite(); }

// The "along" camera of camera.h: axis 0 (x) or 1 (y) is the length.
Camera Along(const Bounds& b, int axis, const Points3f* points) {
  const int side = 1 - axis;
  const Eigen::Vector3f e = b.Extent(), c = b.Center();
  Eigen::Vector3f eye = c, target = c;
  eye[axis] = b.min[axis];
  target[axis] = b.max[axis];
  eye.z() = target.z() = b.min.z() + e.z() * (2.0f / 3.0f);
  if (points != nullptr && !points->empty()) {
    // Box of the points in each end slab: [lateral lo, hi], [z lo, hi].
    float lo[2][2] = {{INFINITY, INFINITY}, {INFINITY, INFINITY}}, hi[2][2] = {{-INFINITY, -INFINITY}, {-INFINITY, -INFINITY}};
    const float slab = 0.05f * e[axis];
    for (const Eigen::Vector3f& p : *points) {
      const int end = p[axis] <= b.min[axis] + slab ? 0 : p[axis] >= b.max[axis] - slab ? 1 : -1;
      if (end < 0) continue;
      lo[end][0] = std::min(lo[end][0], p[side]);
      hi[end][0] = std::max(hi[end][0], p[side]);
      lo[end][1] = std::min(lo[end][1], p.z());
      hi[end][1] = std::max(hi[end][1], p.z());
    }
    if (lo[0][0] <= hi[0][0] && lo[1][0] <= hi[1][0]) {
      eye[side] = 0.5f * (lo[0][0] + hi[0][0]);
      eye.z() = lo[0][1] + (hi[0][1] - lo[0][1]) * (2.0f / 3.0f);
      target[side] = 0.5f * (lo[1][0] + hi[1][0]);
      target.z() = 0.5f * (lo[1][1] + hi[1][1]);
    }
  }
  return Camera{eye, target, Eigen::Vector3f::UnitZ(), 60.0f};
}

}  // namespace

const std::vector<std::string>& CameraNames() {
  static const std::vector<std::string> names = {"iso", "top", "side", "along"};
  return names;
}

Outcome<Camera> NamedCamera(const std::string& name, const Bounds& bounds, float aspect, const Points3f* points) {
  if (!(aspect > 0.0f) || !std::isfinite(aspect)) return Error{"camera: aspect ratio is not positive"};
  const Bounds b = Padded(bounds);
  const Eigen::Vector3f e = b.Extent();
  const bool long_x = e.x() >= e.y();
  if (name == "iso") {
    const float down = Radians(35.0f);
    const Eigen::Vector3f d(std::cos(down) * 0.70710678f, std::cos(down) * 0.70710678f, -std::sin(down));
    return Fit(b, d, Eigen::Vector3f::UnitZ(), 40.0f, aspect);
  }
  if (name == "top") return Fit(b, -Eigen::Vector3f::UnitZ(), Eigen::Vector3f::UnitY(), 40.0f, aspect);
  if (name == "side") {
    const Eigen::Vector3f d = long_x ? Eigen::Vector3f::UnitY() : Eigen::Vector3f(-1, 0, 0);
    return Fit(b, d, Eigen::Vector3f::UnitZ(), 40.0f, aspect);
  }
  if (name == "along") return Along(b, long_x ? 0 : 1, points);
  std::string known;
  for (const std::string& n : CameraNames()) known += (known.empty() ? "" : ", ") + n;
  return Error{"camera: unknown camera name '" + name + "' (known: " + known + ", or an explicit eye/target/up/fov)"};
}

Status CheckCamera(const Camera& camera) {
  if (!Finite(camera.eye) || !Finite(camera.target) || !Finite(camera.up) || !std::isfinite(camera.fov_y_deg)) {
    return Error{"camera: eye, target, up and fov must be finite"};
  }
  const Eigen::Vector3f d = camera.target - camera.eye;
  if (d.norm() < 1e-6f) return Error{"camera: the eye is on the target"};
  if (camera.up.norm() < 1e-6f || d.normalized().cross(camera.up.normalized()).norm() < 1e-4f) {
    return Error{"camera: up is zero or along the view direction"};
  }
  if (!(camera.fov_y_deg > 1.0f && camera.fov_y_deg < 170.0f)) {
    return Error{"camera: field of view " + std::to_string(camera.fov_y_deg) + " deg is not in (1, 170)"};
  }
  return std::nullopt;
}

Eigen::Matrix4f ViewMatrix(const Camera& camera) {
  const Eigen::Vector3f f = (camera.target - camera.eye).normalized();
  const Eigen::Vector3f s = f.cross(camera.up).normalized();
  const Eigen::Vector3f u = s.cross(f);
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(camera.eye);
  m(1, 3) = -u.dot(camera.eye);
  m(2, 3) = f.dot(camera.eye);
  return m;
}

Eigen::Matrix4f ProjectionMatrix(float fov_y_deg, float aspect, float near_m, float far_m) {
  const float f = 1.0f / std::tan(0.5f * Radians(fov_y_deg));
  Eigen::Matrix4f m = Eigen::Matrix4f::Zero();
  m(0, 0) = f / aspect;
  m(1, 1) = f;
  m(2, 2) = (far_m + near_m) / (near_m - far_m);
  m(2, 3) = 2.0f * far_m * near_m / (near_m - far_m);
  m(3, 2) = -1.0f;
  return m;
}

DepthRange DepthRangeOf(const Camera& camera, const Bounds& bounds) {
  const Eigen::Vector3f d = (camera.target - camera.eye).normalized();
  float lo = INFINITY, hi = -INFINITY;
  for (const Eigen::Vector3f& corner : Padded(bounds).Corners()) {
    const float z = (corner - camera.eye).dot(d);
    lo = std::min(lo, z);
    hi = std::max(hi, z);
  }
  // A far/near ratio of at most 1e4 keeps the 24-bit depth buffer resolving the model.
  hi = std::max(hi * 1.01f, 1e-2f);
  return DepthRange{std::max(lo * 0.99f, hi * 1e-4f), hi};
}

}  // namespace adit::render
