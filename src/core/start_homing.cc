#include "core/start_homing.h"

#include <algorithm>
#include <cmath>

#include "base/reason_text.h"
#include "slam/scan_matcher.h"

namespace adit {

bool HomingParams::IsValid(std::string* why) const {
  auto fail = [why](const char* text) {
    if (why != nullptr) *why = text;
    return false;
  };
  if (!(radius_m > 0 && radius_m <= 1000)) return fail("homing.radius_m must be in (0, 1000]");
  if (!(every_m > 0 && every_m <= 100)) return fail("homing.every_m must be in (0, 100]");
  if (!(handover_m > 0 && handover_m <= 100)) return fail("homing.handover_m must be in (0, 100]");
  if (!(handover_yaw_rad > 0 && handover_yaw_rad <= 3.15)) return fail("homing.handover_yaw_rad must be in (0, 3.15]");
  if (!(window_m >= 0 && window_m <= 50)) return fail("homing.window_m must be in [0, 50]");
  if (!(window_yaw_rad >= 0 && window_yaw_rad <= 1)) return fail("homing.window_yaw_rad must be in [0, 1]");
  if (!(inlier_fraction_min > 0 && inlier_fraction_min <= 1)) return fail("homing.inlier_fraction_min must be in (0, 1]");
  return true;
}

namespace {

// Step 1's reference is the walls as lines, not as the laser's samples: consecutive returns
// less than kJoinM apart are joined by points every kFillM. A scan samples a wall densely
// near the laser and metres apart at grazing incidence, and a match scores by points that
// land near reference points -- so on the samples alone it slid the scan's dense near part
// onto the reference's, towards the start (rails seed 1: 3.3 m, with 75 % of the points
// fitting), and only the face behind said otherwise.
constexpr double kJoinM = 1.0;
constexpr double kFillM = 0.05;

PointCloud2 JoinedWalls(const PointCloud2& scan) {
  PointCloud2 joined;
  for (int i = 0; i < scan.size(); ++i) {
    const Eigen::Vector2d& a = scan.points_m[i];
    joined.points_m.push_back(a);
    if (i + 1 == scan.size()) break;
    const Eigen::Vector2d step = scan.points_m[i + 1] - a;
    const double gap_m = step.norm();
    if (!(gap_m <= kJoinM)) continue;
    const int fills = static_cast<int>(gap_m / kFillM);
    for (int k = 1; k < fills; ++k) joined.points_m.push_back(a + step * (static_cast<double>(k) / fills));
  }
  return joined;
}

}  // namespace

void StartHoming::ObserveStart(const PointCloud2& scan_base, bool rear, const Pose2& T_odom_base, double odometer_m) {
  if (odometer_m >= kStillM) return;
  bool& have = rear ? have_rear_ : have_front_;
  if (have) return;
  if (!have_front_ && !have_rear_) start_ = T_odom_base;
  AppendTransformed(JoinedWalls(scan_base), T_odom_base, &reference_);
  have = true;
}

void StartHoming::BeginRetract(const Route& route, const Pose2& T_odom_base, double odometer_m) {
  route_ = route.breadcrumbs;
  // Breadcrumbs ahead of the vehicle are where it has been and backed away from (a back-up
  // before a narrow mouth): the route back starts behind them.
  const double c = std::cos(T_odom_base.yaw_rad), s = std::sin(T_odom_base.yaw_rad);
  while (route_.size() > 1 &&
         c * (route_.back().x_m - T_odom_base.x_m) + s * (route_.back().y_m - T_odom_base.y_m) > 0.0) {
    route_.pop_back();
  }
  const Point2 here{T_odom_base.x_m, T_odom_base.y_m};
  if (route_.empty() || std::hypot(here.x_m - route_.back().x_m, here.y_m - route_.back().y_m) > 1e-6) {
    route_.push_back(here);
  }
  route_along_m_.assign(route_.size(), 0.0);
  for (std::size_t i = 1; i < route_.size(); ++i) {
    route_along_m_[i] =
        route_along_m_[i - 1] + std::hypot(route_[i].x_m - route_[i - 1].x_m, route_[i].y_m - route_[i - 1].y_m);
  }
  retract_odometer_m_ = odometer_m;
}

double StartHoming::FromStartM(const Pose2& T_odom_base, double odometer_m) const {
  if (corrected_) {
    const Pose2 pose = Correct(T_odom_base);
    return std::hypot(pose.x_m - start_.x_m, pose.y_m - start_.y_m);
  }
  if (route_.size() < 2) return std::numeric_limits<double>::infinity();
  return AlongRouteM(odometer_m);
}

double StartHoming::AlongRouteM(double odometer_m) const {
  return std::max(0.0, route_along_m_.back() - (odometer_m - retract_odometer_m_));
}

Point2 StartHoming::RoutePoint(double along_m) const {
  along_m = std::clamp(along_m, 0.0, route_along_m_.back());
  // The segment holding along_m; a zero-length one (only the appended last can be) is
  // skipped for its predecessor.
  std::size_t i = 0;
  while (i + 2 < route_.size() && route_along_m_[i + 1] < along_m) ++i;
  const double length_m = route_along_m_[i + 1] - route_along_m_[i];
  const double f = length_m > 0.0 ? std::clamp((along_m - route_along_m_[i]) / length_m, 0.0, 1.0) : 0.0;
  const Point2& a = route_[i];
  const Point2& b = route_[i + 1];
  return Point2{a.x_m + f * (b.x_m - a.x_m), a.y_m + f * (b.y_m - a.y_m)};
}

Pose2 StartHoming::RoutePose(const Pose2& T_odom_base, double odometer_m) const {
  if (route_.size() < 2 || !(route_along_m_.back() > 0.0)) return Correct(T_odom_base);
  const double along_m = AlongRouteM(odometer_m);
  const Point2 at = RoutePoint(along_m);
  // The route's direction over kDirectionM either side: one 0.5 m segment turns with every
  // centimetre the breadcrumbs wander. The vehicle lies along it, facing either way (it may
  // have driven a stretch backwards): the way nearer odometry's heading, which drifts by
  // tenths of a radian, not by half a turn.
  constexpr double kDirectionM = 1.0;
  const Point2 from = RoutePoint(along_m - kDirectionM);
  const Point2 to = RoutePoint(along_m + kDirectionM);
  double yaw_rad = std::atan2(to.y_m - from.y_m, to.x_m - from.x_m);
  if (std::abs(WrapAngle(yaw_rad - T_odom_base.yaw_rad)) > 0.5 * M_PI) yaw_rad = WrapAngle(yaw_rad + M_PI);
  return Pose2{at.x_m, at.y_m, yaw_rad};
}

bool StartHoming::Due(const Pose2& T_odom_base, double odometer_m) const {
  if (!params_.enabled || route_.size() < 2) return false;
  if (last_odometer_m_ && odometer_m - *last_odometer_m_ < params_.every_m) return false;
  return FromStartM(T_odom_base, odometer_m) <= params_.radius_m;
}

bool StartHoming::Exceeds(const Pose2& delta) const {
  return std::hypot(delta.x_m, delta.y_m) > params_.handover_m || std::abs(delta.yaw_rad) > params_.handover_yaw_rad;
}

namespace {

std::string Moves(const Pose2& delta) {
  return "(" + Fixed2(delta.x_m) + ", " + Fixed2(delta.y_m) + ") m, " + Fixed2(delta.yaw_rad) + " rad";
}

// Step 4's matcher: the likelihood grid at 0.2 m (not SLAM's 0.1 m) keeps the search cheap
// (+-3 m: ~1k offsets a yaw); ICP then refines to the laser's noise.
ScanMatchParams HomingMatchParams(const HomingParams& params) {
  ScanMatchParams match;
  match.correlative_always = true;
  match.correlative.resolution_m = 0.2;
  match.correlative.kernel_sigma_m = 0.2;
  match.correlative.window_xy_m = params.window_m;
  match.correlative.window_yaw_rad = params.window_yaw_rad;
  match.correlative.yaw_step_rad = 0.02;
  match.correlative.points_max = 180;
  return match;
}

}  // namespace

std::vector<Event> StartHoming::Update(const PointCloud2& front_base, const PointCloud2& rear_base,
                                       const Pose2& T_odom_base, double odometer_m) {
  std::vector<Event> events;
  last_odometer_m_ = odometer_m;
  if (!handed_over_) {
    handed_over_ = true;
    const Pose2 on_route = RoutePose(T_odom_base, odometer_m);
    const Pose2 off = Between(on_route, Correct(T_odom_base));
    if (Exceeds(off)) {
      T_start_odom_ = on_route * T_odom_base.Inverse();
      corrected_ = true;
      events.push_back(Event{"homing", Fixed2(FromStartM(T_odom_base, odometer_m)) +
                                           " m from the start along the route, the pose is off the route's point by " +
                                           Moves(off) + ": the route's point replaces it"});
    }
  }
  if (reference_.empty()) return events;
  if (std::optional<Event> event = Match(front_base, rear_base, T_odom_base)) events.push_back(std::move(*event));
  return events;
}

std::optional<Event> StartHoming::Match(const PointCloud2& front_base, const PointCloud2& rear_base,
                                        const Pose2& T_odom_base) {
  PointCloud2 scan = front_base;
  scan.points_m.insert(scan.points_m.end(), rear_base.points_m.begin(), rear_base.points_m.end());
  const Pose2 guess = Correct(T_odom_base);
  const ScanMatchResult result = MatchScans(reference_, scan, guess, HomingMatchParams(params_));
  std::string why;
  if (!result.ok()) {
    why = result.failure;
  } else if (!result.converged) {
    why = "ICP did not converge";
  } else if (result.degenerate) {
    why = "nothing in view fixes the pose along the drift";
  } else if (result.inlier_fraction < params_.inlier_fraction_min) {
    why = Fixed2(result.inlier_fraction) + " of the points fit, < " + Fixed2(params_.inlier_fraction_min);
  }
  if (!why.empty()) {
    // The first unaccepted match is reported; the rest are counted in the next accepted one.
    return unaccepted_++ == 0 ? std::optional<Event>(Event{"homing_failed", "no match to the start's scans yet: " + why})
                              : std::nullopt;
  }
  const Pose2 moved = Between(guess, result.T_ref_scan);
  const bool replace = Exceeds(moved);
  const bool first = !matched_;
  matched_ = true;
  std::string detail = "matched the start's scans " +
                       Fixed2(std::hypot(result.T_ref_scan.x_m - start_.x_m, result.T_ref_scan.y_m - start_.y_m)) +
                       " m from the start (" + Fixed2(result.inlier_fraction) + " of the points fit";
  if (unaccepted_ > 0) detail += ", after " + std::to_string(unaccepted_) + " matches that were not";
  unaccepted_ = 0;
  if (replace) {
    T_start_odom_ = result.T_ref_scan * T_odom_base.Inverse();
    corrected_ = true;
    return Event{"homing", detail + "): the pose moves by " + Moves(moved)};
  }
  // A confirmation is reported once, not at every metre.
  if (!first) return std::nullopt;
  return Event{"homing", detail + "): the pose agrees, within " + Moves(moved)};
}

}  // namespace adit
