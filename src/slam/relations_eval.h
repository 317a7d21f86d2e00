// The relative-error metric of R. Kümmerle, B. Steder, C. Dornhege, M. Ruhnke, G. Grisetti,
// C. Stachniss, A. Kleiner, "On measuring the accuracy of SLAM algorithms", Autonomous Robots
// 27:387-407, 2009 (eq. (1)-(3)): the error of a trajectory is measured on relative poses
// between pairs of its own poses, against reference relations made by hand-verified matching,
// so that no global frame and no single early error dominate.
//
//   1. For each relation (t1, t2, z = T_1_2): find the trajectory's poses at t1 and t2
//      exactly (within stamp_tolerance_us; a relation with a missing stamp is counted and
//      reported, never silently dropped).
//   2. delta = Between(est(t1), est(t2)) (the pose at t2 in the frame of the pose at t1);
//      error = z^-1 * delta (the "ominus" of eq. (2)).
//   3. Translational error |error.t| in metres, rotational |error.yaw| in degrees.
//   4. Mean and standard deviation of each over the relations found (eq. (3) uses the
//      absolute errors; the std is the population one, divisor n: the paper reports
//      "mean +- std" of the errors without saying which, and for n ~ 1000 the two agree to
//      0.05 %).
//
// Relations files (../shared/data/SOURCES.md sec. 2): `t1 t2 x y z roll pitch yaw` per line,
// '#' comments, any whitespace; t1 may be later than t2.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "base/error.h"
#include "base/pose2.h"
#include "base/time.h"
#include "io/map_writers.h"

namespace adit::slam {

struct Relation {
  TimeUs t1_us = 0;
  TimeUs t2_us = 0;
  Pose2 T_1_2;            // the pose at t2 in the frame of the pose at t1
  std::int64_t line = 0;  // 1-based line in the file, for messages
};

// Parses a relations file; "NAME:LINE: why" on a malformed line.
Outcome<std::vector<Relation>> ParseRelations(std::string_view text, const std::string& name);

struct RelationsEvalParams {
  TimeUs stamp_tolerance_us = 10;  // 1e-5 s: the relation files' stamps are to the microsecond
  TimeUs duration_us_max = 0;      // > 0: only relations with |t2 - t1| <= this (0: all)
};

struct ErrorStats {
  double mean = 0.0;
  double std = 0.0;  // population (divisor n)
  double max = 0.0;
};

struct RelationsEvalResult {
  std::int64_t relations_total = 0;    // in the file
  std::int64_t relations_selected = 0; // passing duration_us_max
  std::int64_t relations_evaluated = 0;
  std::int64_t relations_missing = 0;  // a stamp without a trajectory pose within tolerance
  std::int64_t first_missing_line = 0; // 0 when none is missing
  ErrorStats translation_m;
  ErrorStats rotation_deg;
};

// `trajectory` need not be sorted (a sorted copy is searched).
RelationsEvalResult EvaluateRelations(const std::vector<StampedPose>& trajectory,
                                      const std::vector<Relation>& relations,
                                      const RelationsEvalParams& params);

}  // namespace adit::slam
