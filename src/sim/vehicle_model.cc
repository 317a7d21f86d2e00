#include "sim/vehicle_model.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "base/check.h"

namespace adit::sim {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

std::string Num(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.3f", v);
  return buffer;
}

// A plan rectangle: centre, yaw, half sizes.
struct Rect2 {
  Vector2d c;
  double yaw;
  double hx, hy;
  Vector2d Axis(int k) const { return k == 0 ? Vector2d(std::cos(yaw), std::sin(yaw)) : Vector2d(-std::sin(yaw), std::cos(yaw)); }
  std::vector<Point2> Corners() const {
    const Vector2d ax = Axis(0) * hx, ay = Axis(1) * hy;
    const Vector2d p[4] = {c - ax - ay, c + ax - ay, c + ax + ay, c - ax + ay};  // CCW
    return {{p[0].x(), p[0].y()}, {p[1].x(), p[1].y()}, {p[2].x(), p[2].y()}, {p[3].x(), p[3].y()}};
  }
};

// Separating axes for two oriented rectangles (overlap includes touching).
bool RectsOverlap(const Rect2& a, const Rect2& b) {
  const Vector2d d = b.c - a.c;
  for (const Rect2* r : {&a, &b}) {
    for (int k = 0; k < 2; ++k) {
      const Vector2d axis = r->Axis(k);
      const double ra = a.hx * std::abs(a.Axis(0).dot(axis)) + a.hy * std::abs(a.Axis(1).dot(axis));
      const double rb = b.hx * std::abs(b.Axis(0).dot(axis)) + b.hy * std::abs(b.Axis(1).dot(axis));
      if (std::abs(d.dot(axis)) > ra + rb) return false;
    }
  }
  return true;
}

// Liang-Barsky: does segment p..q (body frame) meet the box |x| <= hx, |y| <= hy?
bool SegmentMeetsBox(const Vector2d& p, const Vector2d& q, double hx, double hy) {
  double lo = 0.0, hi = 1.0;
  const Vector2d d = q - p;
  const double half[2] = {hx, hy};
  for (int k = 0; k < 2; ++k) {
    for (const double side : {-1.0, 1.0}) {
      // Inside: side * (p + u d)[k] <= half[k].
      const double num = half[k] - side * p[k], den = side * d[k];
      if (den == 0.0) {
        if (num < 0.0) return false;
      } else if (den > 0.0) {
        hi = std::min(hi, num / den);
      } else {
        lo = std::max(lo, num / den);
      }
      if (lo > hi) return false;
    }
  }
  return true;
}

// Squared distance from a point to the box [lo, hi] (axis-aligned, body frame).
double PointBoxDistSq(const Vector3d& p, const Vector3d& lo, const Vector3d& hi) {
  const Vector3d clamped = p.cwiseMax(lo).cwiseMin(hi);
  return (p - clamped).squaredNorm();
}

// The distance from a segment to a box is a convex function of the segment parameter, so
// golden-section search finds its minimum; 80 iterations shrink the bracket by 1e-17.
double SegmentBoxDistSq(const Vector3d& a, const Vector3d& b, const Vector3d& lo, const Vector3d& hi) {
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double u0 = 0.0, u1 = 1.0;
  auto f = [&](double u) { return PointBoxDistSq(a + u * (b - a), lo, hi); };
  double m1 = u1 - g * (u1 - u0), m2 = u0 + g * (u1 - u0);
  double f1 = f(m1), f2 = f(m2);
  for (int i = 0; i < 80; ++i) {
    if (f1 <= f2) {
      u1 = m2; m2 = m1; f2 = f1; m1 = u1 - g * (u1 - u0); f1 = f(m1);
    } else {
      u0 = m1; m1 = m2; f1 = f2; m2 = u0 + g * (u1 - u0); f2 = f(m2);
    }
  }
  return std::min({f(0.0), f(1.0), f1, f2});
}

// Unit circle at the origin vs a convex polygon (CCW).
bool UnitCircleMeetsPolygon(const std::vector<Vector2d>& poly) {
  bool inside = true;
  for (std::size_t k = 0; k < poly.size(); ++k) {
    const Vector2d& p = poly[k];
    const Vector2d& q = poly[(k + 1) % poly.size()];
    const Vector2d e = q - p;
    if (e.x() * (-p.y()) - e.y() * (-p.x()) < 0.0) inside = false;
    const double u = std::clamp(-p.dot(e) / e.squaredNorm(), 0.0, 1.0);
    if ((p + u * e).squaredNorm() <= 1.0) return true;
  }
  return inside;
}

struct Body {
  Pose2 pose;
  double hx, hy;   // half length, half width
  double z_bottom, z_top;
  Rect2 Footprint() const { return Rect2{Vector2d(pose.x_m, pose.y_m), pose.yaw_rad, hx, hy}; }
  Vector3d ToBody(const Vector3d& p) const {
    const double c = std::cos(pose.yaw_rad), s = std::sin(pose.yaw_rad);
    const double dx = p.x() - pose.x_m, dy = p.y() - pose.y_m;
    return Vector3d(c * dx + s * dy, -s * dx + c * dy, p.z());
  }
};

bool ShapeMeetsBody(const Shape& shape, const Body& body) {
  if (const Box* b = std::get_if<Box>(&shape)) {
    if (b->center_m.z() + b->half_extent_m.z() < body.z_bottom || b->center_m.z() - b->half_extent_m.z() > body.z_top) return false;
    return RectsOverlap(body.Footprint(), Rect2{b->center_m.head<2>(), b->yaw_rad, b->half_extent_m.x(), b->half_extent_m.y()});
  }
  if (const Cylinder* c = std::get_if<Cylinder>(&shape)) {
    if (c->z_max_m < body.z_bottom || c->z_min_m > body.z_top) return false;
    const Vector3d p = body.ToBody(Vector3d(c->x_m, c->y_m, 0.0));
    const double dx = std::max(std::abs(p.x()) - body.hx, 0.0), dy = std::max(std::abs(p.y()) - body.hy, 0.0);
    return dx * dx + dy * dy <= c->radius_m * c->radius_m;
  }
  const Vector3d lo(-body.hx, -body.hy, body.z_bottom), hi(body.hx, body.hy, body.z_top);
  if (const Capsule* c = std::get_if<Capsule>(&shape)) {
    return SegmentBoxDistSq(body.ToBody(c->a_m), body.ToBody(c->b_m), lo, hi) <= c->radius_m * c->radius_m;
  }
  // Ellipsoid: its horizontal sections are similar ellipses, largest nearest the centre's
  // height, so the body meets it iff its footprint meets the section at the height of the
  // body's z range closest to the centre.
  const Ellipsoid& e = std::get<Ellipsoid>(shape);
  const double z = std::clamp(e.center_m.z(), body.z_bottom, body.z_top);
  const double h = (z - e.center_m.z()) / e.semi_axis_m.z();
  if (h * h >= 1.0) return false;
  const double k = std::sqrt(1.0 - h * h);
  const double c = std::cos(e.yaw_rad), s = std::sin(e.yaw_rad);
  std::vector<Vector2d> poly;
  for (const Point2& p : body.Footprint().Corners()) {
    const double dx = p.x_m - e.center_m.x(), dy = p.y_m - e.center_m.y();
    poly.emplace_back((c * dx + s * dy) / (k * e.semi_axis_m.x()), (-s * dx + c * dy) / (k * e.semi_axis_m.y()));
  }
  return UnitCircleMeetsPolygon(poly);
}

// Sutherland-Hodgman: the footprint clipped to a convex CCW region.
std::vector<Point2> Clip(std::vector<Point2> poly, const std::vector<Point2>& region) {
  for (std::size_t k = 0; k < region.size() && !poly.empty(); ++k) {
    const Point2& a = region[k];
    const Point2& b = region[(k + 1) % region.size()];
    auto side = [&](const Point2& p) { return (b.x_m - a.x_m) * (p.y_m - a.y_m) - (b.y_m - a.y_m) * (p.x_m - a.x_m); };
    std::vector<Point2> out;
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const Point2& p = poly[i];
      const Point2& q = poly[(i + 1) % poly.size()];
      const double sp = side(p), sq = side(q);
      if (sp >= 0) out.push_back(p);
      if ((sp >= 0) != (sq >= 0)) {
        const double u = sp / (sp - sq);
        out.push_back(Point2{p.x_m + u * (q.x_m - p.x_m), p.y_m + u * (q.y_m - p.y_m)});
      }
    }
    poly = std::move(out);
  }
  return poly;
}

Collision CheckWalls(const World& world, const Body& body) {
  const SegmentGrid& g = world.grid();
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const Point2& p : body.Footprint().Corners()) {
    x0 = std::min(x0, p.x_m); x1 = std::max(x1, p.x_m); y0 = std::min(y0, p.y_m); y1 = std::max(y1, p.y_m);
  }
  auto cell = [&](double v, double o, int n) { return std::clamp(static_cast<int>(std::floor((v - o) * g.inv_cell)), 0, n - 1); };
  for (int iy = cell(y0, g.y0_m, g.ny); iy <= cell(y1, g.y0_m, g.ny); ++iy) {
    for (int ix = cell(x0, g.x0_m, g.nx); ix <= cell(x1, g.x0_m, g.nx); ++ix) {
      const int c = iy * g.nx + ix;
      for (std::uint32_t k = g.cell_begin[c]; k < g.cell_begin[c + 1]; ++k) {
        const WallSegment& s = world.walls()[g.cell_segments[k].index];
        const Vector3d a = body.ToBody(Vector3d(s.a.x_m, s.a.y_m, 0)), b = body.ToBody(Vector3d(s.b.x_m, s.b.y_m, 0));
        if (SegmentMeetsBox(a.head<2>(), b.head<2>(), body.hx, body.hy)) {
          return Collision{true, "wall " + std::to_string(g.cell_segments[k].index) + " from (" + Num(s.a.x_m) + ", " +
                                     Num(s.a.y_m) + ") to (" + Num(s.b.x_m) + ", " + Num(s.b.y_m) + ")"};
        }
      }
    }
  }
  return {};
}

Collision CheckRoofAndSteps(const World& world, const Body& body, double floor_z, double step_m_max) {
  const std::vector<Point2> footprint = body.Footprint().Corners();
  for (const HeightRegion& r : world.regions()) {
    const std::vector<Point2> part = Clip(footprint, r.polygon);
    for (const Point2& p : part) {  // planes are linear: extremes are at the vertices
      const double roof = r.ceiling.At(p.x_m, p.y_m);
      if (roof < body.z_top) {
        return Collision{true, "roof of '" + r.name + "' at " + Num(roof) + " m is below the vehicle top " + Num(body.z_top) + " m"};
      }
      const double floor = r.floor.At(p.x_m, p.y_m);
      if (floor - floor_z > step_m_max) {
        return Collision{true, "floor of '" + r.name + "' rises " + Num(floor - floor_z) + " m > step_m_max " + Num(step_m_max) + " m"};
      }
    }
  }
  return {};
}

}  // namespace

bool VehicleModelParams::IsValid(std::string* why) const {
  auto fail = [why](const char* text) {
    if (why != nullptr) *why = text;
    return false;
  };
  if (!body.IsValid(why)) return false;
  if (!(latency_us >= 0 && latency_us <= 5000000)) return fail("vehicle_model.latency_us must be in [0, 5e6]");
  if (!(accel_mps2 > 0 && accel_mps2 <= 20)) return fail("vehicle_model.accel_mps2 must be in (0, 20]");
  if (!(curvature_rate_inv_m_per_s > 0)) return fail("vehicle_model.curvature_rate_inv_m_per_s must be > 0");
  if (!(slip_mean >= 0 && slip_mean < 1)) return fail("vehicle_model.slip_mean must be in [0, 1)");
  if (!(slip_sigma >= 0 && slip_sigma <= 0.5)) return fail("vehicle_model.slip_sigma must be in [0, 0.5]");
  if (!(yaw_slip_sigma_rad_per_sqrt_m >= 0 && yaw_slip_sigma_rad_per_sqrt_m <= 1)) return fail("vehicle_model.yaw_slip_sigma_rad_per_sqrt_m must be in [0, 1]");
  if (!(clearance_m >= 0 && clearance_m < body.height_m)) return fail("vehicle_model.clearance_m must be in [0, body.height_m)");
  if (!(step_m_max >= 0 && step_m_max <= 1)) return fail("vehicle_model.step_m_max must be in [0, 1]");
  if (!(wheel_base_m > 0 && wheel_base_m <= body.length_m)) return fail("vehicle_model.wheel_base_m must be in (0, body.length_m]");
  if (!(track_m > 0 && track_m <= body.width_m)) return fail("vehicle_model.track_m must be in (0, body.width_m]");
  if (!(wheel_width_m > 0 && wheel_patch_m > 0)) return fail("vehicle_model.wheel_width_m and wheel_patch_m must be > 0");
  if (!(commands_max >= 1 && commands_max <= 1000000)) return fail("vehicle_model.commands_max must be in [1, 1e6]");
  return true;
}

Collision CheckCollision(const World& world, const Pose2& T_world_base, const VehicleModelParams& params) {
  double floor_z = 0.0;
  world.FloorAt(T_world_base.x_m, T_world_base.y_m, &floor_z);
  const Body body{T_world_base, 0.5 * params.body.length_m, 0.5 * params.body.width_m,
                  floor_z + params.clearance_m, floor_z + params.body.height_m};
  Collision walls = CheckWalls(world, body);
  if (walls.hit) return walls;
  for (const Obstacle& o : world.obstacles()) {
    if (ShapeMeetsBody(o.shape, body)) return Collision{true, "obstacle '" + o.name + "'"};
  }
  return CheckRoofAndSteps(world, body, floor_z, params.step_m_max);
}

std::vector<bool> WheelsOnRails(const World& world, const Pose2& T_world_base, const VehicleModelParams& params) {
  std::vector<bool> on(4, false);
  const double fwd[4] = {0.5, 0.5, -0.5, -0.5}, left[4] = {0.5, -0.5, 0.5, -0.5};
  for (int w = 0; w < 4; ++w) {
    const Point2 c = T_world_base * Point2{fwd[w] * params.wheel_base_m, left[w] * params.track_m};
    const Rect2 patch{Vector2d(c.x_m, c.y_m), T_world_base.yaw_rad, 0.5 * params.wheel_patch_m, 0.5 * params.wheel_width_m};
    for (const Obstacle& o : world.obstacles()) {
      const Box* rail = std::get_if<Box>(&o.shape);
      if (!o.is_rail || rail == nullptr) continue;
      if (RectsOverlap(patch, Rect2{rail->center_m.head<2>(), rail->yaw_rad, rail->half_extent_m.x(), rail->half_extent_m.y()})) {
        on[w] = true;
        break;
      }
    }
  }
  return on;
}

VehicleModel::VehicleModel(const VehicleModelParams& params, const Pose2& start) : params_(params), pose_(start) {
  std::string why;
  ADIT_CHECK(params_.IsValid(&why));
}

void VehicleModel::Command(TimeUs time_us, const adit::Command& command) {
  ADIT_CHECK(pending_.empty() || time_us + params_.latency_us >= pending_.back().apply_us);
  ADIT_CHECK(static_cast<std::int64_t>(pending_.size()) < params_.commands_max);
  pending_.push_back(Pending{time_us + params_.latency_us, command});
}

VehicleStep VehicleModel::Step(const World& world, TimeUs now_us, TimeUs dt_us, Rng& rng) {
  ADIT_CHECK(dt_us > 0);
  // A command due at or before the step's start drives the whole step.
  while (!pending_.empty() && pending_.front().apply_us <= now_us) {
    active_ = pending_.front().command;
    pending_.pop_front();
  }
  const double dt = UsToSeconds(dt_us);
  const VehicleParams& b = params_.body;
  // Limits: clamp the targets, then slew towards them.
  const double target_v = active_.stop ? 0.0 : std::clamp(active_.speed_mps, -b.speed_mps_max, b.speed_mps_max);
  const double target_k = std::clamp(active_.curvature_inv_m, -b.curvature_inv_m_max, b.curvature_inv_m_max);
  const bool slowing = active_.stop || std::abs(target_v) < std::abs(speed_mps_) || target_v * speed_mps_ < 0;
  const double dv_max = (slowing ? b.decel_mps2 : params_.accel_mps2) * dt;
  speed_mps_ += std::clamp(target_v - speed_mps_, -dv_max, dv_max);
  const double dk_max = params_.curvature_rate_inv_m_per_s * dt;
  curvature_inv_m_ += std::clamp(target_k - curvature_inv_m_, -dk_max, dk_max);
  // Slip: the ground moves less (or more) than the wheels turn; the steering skids.
  const double slip = params_.slip_mean + params_.slip_sigma * rng.Gaussian();
  const double ground_v = speed_mps_ * (1.0 - slip);
  const double s = ground_v * dt;
  const double skid = params_.yaw_slip_sigma_rad_per_sqrt_m * std::sqrt(std::abs(s)) * rng.Gaussian();
  Pose2 next = MoveAlongArc(pose_, s, curvature_inv_m_);
  next.yaw_rad = WrapAngle(next.yaw_rad + skid);
  VehicleStep step;
  step.collision = CheckCollision(world, next, params_);
  pose_ = next;
  step.T_world_base = pose_;
  step.speed_mps = ground_v;
  step.wheel_speed_mps = speed_mps_;
  step.distance_m = std::abs(s);
  const std::vector<bool> on = WheelsOnRails(world, pose_, params_);
  for (int w = 0; w < 4; ++w) {
    if (on[w] && !on_rail_[w]) ++step.new_rail_contacts;
  }
  on_rail_ = on;
  rail_contacts_ += step.new_rail_contacts;
  return step;
}

}  // namespace adit::sim
