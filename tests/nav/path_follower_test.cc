// PD path following: converges onto the path, stops at its end, says when it is lost,
// and steers correctly when reversing.
#include <catch2/catch.hpp>
#include <cmath>

#include "nav/path_follower.h"

using namespace adit;
using adit::nav::FollowedPath;
using adit::nav::FollowPath;
using adit::nav::PathFollowerParams;

namespace {

// Unicycle integration of a command for dt_s.
Pose2 Drive(const Pose2& pose, const Command& command, double dt_s) {
  const double ds = command.speed_mps * dt_s;
  const double yaw = pose.yaw_rad + ds * command.curvature_inv_m;
  const double mid = 0.5 * (pose.yaw_rad + yaw);
  return Pose2{pose.x_m + ds * std::cos(mid), pose.y_m + ds * std::sin(mid), yaw};
}

FollowedPath StraightPath(bool backwards) {
  FollowedPath path;
  for (int i = 0; i <= 30; ++i) path.points.push_back({(backwards ? -0.3 : 0.3) * i, 0.0});
  path.backwards = backwards;
  return path;
}

// Runs the follower until done or lost (or 2000 steps); returns the largest |e| seen after
// the first 5 m and the last result.
nav::PathFollowResult Run(FollowedPath* path, Pose2 pose, double* late_error_m, Pose2* end_pose) {
  nav::PathFollowResult result;
  *late_error_m = 0.0;
  double travelled_m = 0.0;
  for (int step = 0; step < 2000; ++step) {
    result = FollowPath(path, pose, VehicleParams{}, PathFollowerParams{});
    if (result.done || result.lost) break;
    const Pose2 next = Drive(pose, result.command, 0.05);
    travelled_m += std::hypot(next.x_m - pose.x_m, next.y_m - pose.y_m);
    pose = next;
    if (travelled_m > 5.0) *late_error_m = std::max(*late_error_m, std::abs(result.lateral_error_m));
  }
  *end_pose = pose;
  return result;
}

}  // namespace

TEST_CASE("follower: from 0.5 m off the path it converges and stops at the end") {
  FollowedPath path = StraightPath(false);
  double late_error_m = 0.0;
  Pose2 end;
  const nav::PathFollowResult result = Run(&path, Pose2{0.0, 0.5, 0.0}, &late_error_m, &end);
  CHECK(result.done);
  CHECK_FALSE(result.lost);
  CHECK(late_error_m < 0.1);
  CHECK(end.x_m == Approx(9.0).margin(0.35));
  CHECK(result.command.stop);
  CHECK(result.command.speed_mps == 0.0);
}

TEST_CASE("follower: backwards along a path behind the vehicle, without turning round") {
  FollowedPath path = StraightPath(true);
  double late_error_m = 0.0;
  Pose2 end;
  const nav::PathFollowResult result = Run(&path, Pose2{0.0, -0.4, 0.1}, &late_error_m, &end);
  CHECK(result.done);
  CHECK(late_error_m < 0.1);
  CHECK(end.x_m == Approx(-9.0).margin(0.35));
  CHECK(std::abs(end.yaw_rad) < 0.2);  // it still faces +x: it reversed all the way
}

TEST_CASE("follower: the first command turns toward the path, forwards and backwards") {
  FollowedPath forward = StraightPath(false);
  // Left of the path, heading along it: turn right (negative curvature), move forwards.
  const auto f = FollowPath(&forward, Pose2{0.0, 0.5, 0.0}, VehicleParams{}, PathFollowerParams{});
  CHECK(f.command.speed_mps > 0.0);
  CHECK(f.command.curvature_inv_m < 0.0);
  // Reversing toward -x, with the vehicle at y = +0.5: the travel direction is -x, so the
  // vehicle is to the right of the path; it must bend its travel to the left (toward y = 0
  // while going -x), which is a positive curvature for the travel direction and so a
  // negative commanded curvature.
  FollowedPath backward = StraightPath(true);
  const auto b = FollowPath(&backward, Pose2{0.0, 0.5, 0.0}, VehicleParams{}, PathFollowerParams{});
  CHECK(b.command.speed_mps < 0.0);
  const Pose2 after = Drive(Pose2{0.0, 0.5, 0.0}, b.command, 1.0);
  CHECK(after.y_m < 0.5);
}

TEST_CASE("follower: lost beyond lateral_error_m_max, done without a path") {
  FollowedPath path = StraightPath(false);
  const auto lost = FollowPath(&path, Pose2{3.0, 1.5, 0.0}, VehicleParams{}, PathFollowerParams{});
  CHECK(lost.lost);
  CHECK(lost.command.stop);
  CHECK(lost.reason.find("off the path by 1.50 m") != std::string::npos);
  FollowedPath empty;
  CHECK(FollowPath(&empty, Pose2{}, VehicleParams{}, PathFollowerParams{}).done);
}

TEST_CASE("follower params: invalid values are named") {
  PathFollowerParams params;
  std::string why;
  CHECK(params.IsValid(&why));
  params.crawl_speed_mps = 1.0;
  CHECK_FALSE(params.IsValid(&why));
  CHECK(why.find("crawl_speed_mps") != std::string::npos);
}
