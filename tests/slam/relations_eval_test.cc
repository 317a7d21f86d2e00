// Tests of the Kümmerle et al. 2009 relative-error metric (slam/relations_eval.h): parsing of
// the relations files' quirks, and the metric on hand-made trajectories with known answers
// (exact relations give zero, a known offset gives its size, a missing stamp is counted).
#include "slam/relations_eval.h"

#include <cmath>

#include <catch2/catch.hpp>

namespace adit::slam {
namespace {

constexpr double kDegPerRad = 57.29577951308232;

std::vector<StampedPose> Line() {
  return {{1'000'000, {0.0, 0.0, 0.0}}, {2'000'000, {1.0, 0.0, 0.0}}, {3'000'000, {2.0, 0.0, 0.0}}};
}

TEST_CASE("relations: parse comments, double spaces, any order of t1 and t2") {
  const std::string text =
      "# timestamp1 timestamp2 x y z roll pitch yaw\n"
      "1.000000 2.000000 1.0 0.0 0.0 0.0 0.0 0.0\n"
      "\n"
      "3.00000  2.00000 -1.0 0.0 0.00000  0.00000 0.00000 0.5\n";
  Outcome<std::vector<Relation>> relations = ParseRelations(text, "r");
  REQUIRE(relations.ok());
  REQUIRE(relations.value().size() == 2);
  CHECK(relations.value()[0].t1_us == 1'000'000);
  CHECK(relations.value()[1].t1_us == 3'000'000);
  CHECK(relations.value()[1].t2_us == 2'000'000);
  CHECK(relations.value()[1].T_1_2.yaw_rad == 0.5);
  CHECK(relations.value()[1].line == 4);
}

TEST_CASE("relations: a malformed line names file and line") {
  Outcome<std::vector<Relation>> bad = ParseRelations("1 2 0 0 0 0 0 0\n1 2 0 0 0 0 0\n", "f.relations");
  REQUIRE_FALSE(bad.ok());
  CHECK(bad.error().message.find("f.relations:2:") == 0);
  CHECK_FALSE(ParseRelations("1 2 0 0 nan 0 0 0\n", "f").ok());
}

TEST_CASE("relations: exact relations give zero error") {
  const std::vector<Relation> relations = {{1'000'000, 2'000'000, {1.0, 0.0, 0.0}, 1},
                                           {3'000'000, 1'000'000, {-2.0, 0.0, 0.0}, 2}};
  const RelationsEvalResult r = EvaluateRelations(Line(), relations, {});
  CHECK(r.relations_evaluated == 2);
  CHECK(r.relations_missing == 0);
  CHECK(r.translation_m.mean == Approx(0.0).margin(1e-12));
  CHECK(r.rotation_deg.mean == Approx(0.0).margin(1e-12));
}

TEST_CASE("relations: known errors give known mean and population std") {
  // Errors 0 m and 0.5 m: mean 0.25, population std 0.25 (sample std would be 0.354).
  const std::vector<Relation> relations = {{1'000'000, 2'000'000, {1.0, 0.0, 0.0}, 1},
                                           {2'000'000, 3'000'000, {1.5, 0.0, 0.0}, 2}};
  const RelationsEvalResult r = EvaluateRelations(Line(), relations, {});
  CHECK(r.translation_m.mean == Approx(0.25));
  CHECK(r.translation_m.std == Approx(0.25));
  CHECK(r.translation_m.max == Approx(0.5));
}

TEST_CASE("relations: the error is in the frame of the relation (rotation, then translation)") {
  // Estimated relative pose (2, 0, 0); relation (2, 0, 0.1): error = z^-1 * delta has zero
  // translation and yaw -0.1 rad.
  const std::vector<Relation> relations = {{1'000'000, 3'000'000, {2.0, 0.0, 0.1}, 1}};
  const RelationsEvalResult r = EvaluateRelations(Line(), relations, {});
  CHECK(r.translation_m.mean == Approx(0.0).margin(1e-12));
  CHECK(r.rotation_deg.mean == Approx(0.1 * kDegPerRad));
  // A rotated start: the estimated poses turned by 90 degrees give the same relative error.
  std::vector<StampedPose> turned;
  for (const StampedPose& p : Line()) turned.push_back({p.time_us, Pose2{0.0, 0.0, 1.5707963267948966} * p.T_map_base});
  const RelationsEvalResult r2 = EvaluateRelations(turned, relations, {});
  CHECK(r2.rotation_deg.mean == Approx(0.1 * kDegPerRad));
  CHECK(r2.translation_m.mean == Approx(0.0).margin(1e-9));
}

TEST_CASE("relations: stamps match within 10 us; a missing stamp is counted, not dropped silently") {
  const std::vector<Relation> relations = {{1'000'005, 2'000'000, {1.0, 0.0, 0.0}, 1},   // 5 us off: found
                                           {1'000'020, 2'000'000, {1.0, 0.0, 0.0}, 2},   // 20 us off: missing
                                           {4'000'000, 2'000'000, {1.0, 0.0, 0.0}, 3}};  // no pose at 4 s
  const RelationsEvalResult r = EvaluateRelations(Line(), relations, {});
  CHECK(r.relations_total == 3);
  CHECK(r.relations_evaluated == 1);
  CHECK(r.relations_missing == 2);
  CHECK(r.first_missing_line == 2);
}

TEST_CASE("relations: duration filter selects the short relations") {
  const std::vector<Relation> relations = {{1'000'000, 2'000'000, {1.0, 0.0, 0.0}, 1},
                                           {1'000'000, 3'000'000, {1.0, 0.0, 0.0}, 2}};
  RelationsEvalParams params;
  params.duration_us_max = 1'500'000;
  const RelationsEvalResult r = EvaluateRelations(Line(), relations, params);
  CHECK(r.relations_selected == 1);
  CHECK(r.relations_evaluated == 1);
  CHECK(r.translation_m.mean == Approx(0.0).margin(1e-12));
}

}  // namespace
}  // namespace adit::slam
