// Path smoothing (nav/path_smoothing.h): the ends stay, a straight path stays, a lattice
// wiggle shrinks, and a short path is left alone.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "nav/path_smoothing.h"

namespace adit::nav {
namespace {

TEST_CASE("smoothing keeps the ends and a straight path, and flattens a lattice wiggle") {
  std::vector<Point2> straight;
  for (int i = 0; i < 12; ++i) straight.push_back(Point2{0.3 * i, 0.2});
  const std::vector<Point2> same = SmoothPath(straight, 2);
  REQUIRE(same.size() == straight.size());
  for (std::size_t i = 0; i < same.size(); ++i) {
    CHECK(same[i].x_m == Approx(straight[i].x_m));
    CHECK(same[i].y_m == Approx(0.2));
  }

  // A one-cell shift (0.1 m) done as a turn out and a turn back: the lattice's S.
  std::vector<Point2> wiggle;
  for (int i = 0; i < 12; ++i) wiggle.push_back(Point2{0.3 * i, i < 6 ? 0.0 : 0.1});
  const std::vector<Point2> smooth = SmoothPath(wiggle, 2);
  CHECK(smooth.front().x_m == wiggle.front().x_m);
  CHECK(smooth.front().y_m == wiggle.front().y_m);
  CHECK(smooth.back().y_m == wiggle.back().y_m);
  // The steepest segment: 0.1 m over one 0.3 m move before, at most 0.1 / 5 per move after.
  double steepest_before = 0.0, steepest_after = 0.0;
  for (std::size_t i = 1; i < wiggle.size(); ++i) {
    steepest_before = std::max(steepest_before, std::abs(wiggle[i].y_m - wiggle[i - 1].y_m));
    steepest_after = std::max(steepest_after, std::abs(smooth[i].y_m - smooth[i - 1].y_m));
  }
  CHECK(steepest_before == Approx(0.1));
  CHECK(steepest_after <= 0.1 / 5 + 1e-12);
  CHECK(SmoothPath(wiggle, 0)[6].y_m == 0.1);  // off
}

TEST_CASE("a two-point path has nothing to smooth") {
  const std::vector<Point2> two = {{0.0, 0.0}, {0.3, 0.1}};
  const std::vector<Point2> out = SmoothPath(two, 3);
  REQUIRE(out.size() == 2);
  CHECK(out[1].y_m == 0.1);
  CHECK(SmoothPath({}, 2).empty());
}

}  // namespace
}  // namespace adit::nav
