// `adit eval relations TRAJECTORY RELATIONS [--max-duration-s S]`: the Kümmerle et al. 2009
// relative-error metric (slam/relations_eval.h) of a TUM trajectory against a relations file,
// printed as one JSON line. Exit 1 when a relation's stamp has no pose in the trajectory (the
// figures are still printed, with the count), so a script cannot miss a partial evaluation.
//
// `adit eval trajectory ESTIMATED TRUTH [--stamp-tolerance-s S]`: the absolute trajectory
// error (slam/trajectory_error.h) of a TUM trajectory against a TUM ground truth, aligned
// (rigid SE(2) fit of the positions), anchored (tied at the first pose) and unaligned, as one
// JSON line. Exit 1, figures still
// printed, when an estimated pose has no truth pose within the tolerance, or none matched.
#include <cstdio>
#include <string>

#include "cli/commands.h"
#include "io/file.h"
#include "io/json_writer.h"
#include "io/map_writers.h"
#include "slam/relations_eval.h"
#include "slam/trajectory_error.h"

namespace adit::cli {
namespace {

int Fail(const std::string& message) {
  std::fprintf(stderr, "adit: %s\n", message.c_str());
  return 2;
}

std::string StatsJson(const slam::ErrorStats& stats) {
  std::string text = JsonLine().Num("mean", stats.mean).Num("std", stats.std).Num("max", stats.max).Finish();
  text.pop_back();  // the newline Finish() adds
  return text;
}

std::string FiguresJson(const slam::AbsoluteErrorFigures& f) {
  std::string text = JsonLine()
                         .Num("translation_rmse_m", f.translation_rmse_m)
                         .Num("translation_mean_m", f.translation_mean_m)
                         .Num("translation_median_m", f.translation_median_m)
                         .Num("translation_max_m", f.translation_max_m)
                         .Num("heading_rms_deg", f.heading_rms_deg)
                         .Num("final_translation_m", f.final_translation_m)
                         .Num("final_heading_deg", f.final_heading_deg)
                         .Finish();
  text.pop_back();
  return text;
}

std::string PoseJson(const Pose2& pose) {
  std::string text = JsonLine().Num("x_m", pose.x_m).Num("y_m", pose.y_m).Num("yaw_rad", pose.yaw_rad).Finish();
  text.pop_back();
  return text;
}

Outcome<std::vector<StampedPose>> ReadTum(const std::string& path) {
  Outcome<std::string> text = ReadFile(path);
  if (!text.ok()) return text.error();
  return ParseTum(text.value(), path);
}

}  // namespace

int RunEvalRelations(const EvalRelationsArgs& args) {
  Outcome<std::string> trajectory_text = ReadFile(args.trajectory);
  if (!trajectory_text.ok()) return Fail(trajectory_text.error().message);
  Outcome<std::vector<StampedPose>> trajectory = ParseTum(trajectory_text.value(), args.trajectory);
  if (!trajectory.ok()) return Fail(trajectory.error().message);
  Outcome<std::string> relations_text = ReadFile(args.relations);
  if (!relations_text.ok()) return Fail(relations_text.error().message);
  Outcome<std::vector<slam::Relation>> relations = slam::ParseRelations(relations_text.value(), args.relations);
  if (!relations.ok()) return Fail(relations.error().message);
  if (!(args.max_duration_s >= 0.0)) return Fail("--max-duration-s must be >= 0");

  slam::RelationsEvalParams params;
  params.duration_us_max = SecondsToUs(args.max_duration_s);
  const slam::RelationsEvalResult result = slam::EvaluateRelations(trajectory.value(), relations.value(), params);
  const std::string line = JsonLine()
                               .Str("metric", "kuemmerle2009_relative")
                               .Str("trajectory", args.trajectory)
                               .Str("relations", args.relations)
                               .Num("max_duration_s", args.max_duration_s)
                               .Int("poses", static_cast<std::int64_t>(trajectory.value().size()))
                               .Int("relations_total", result.relations_total)
                               .Int("relations_selected", result.relations_selected)
                               .Int("relations_evaluated", result.relations_evaluated)
                               .Int("relations_missing", result.relations_missing)
                               .Int("first_missing_line", result.first_missing_line)
                               .Str("std", "population")
                               .Raw("translation_m", StatsJson(result.translation_m))
                               .Raw("rotation_deg", StatsJson(result.rotation_deg))
                               .Finish();
  std::fputs(line.c_str(), stdout);
  if (result.relations_missing > 0) {
    std::fprintf(stderr, "adit: %lld relations have a stamp with no pose in %s (first: %s:%lld)\n",
                 static_cast<long long>(result.relations_missing), args.trajectory.c_str(), args.relations.c_str(),
                 static_cast<long long>(result.first_missing_line));
    return 1;
  }
  return 0;
}

int RunEvalTrajectory(const EvalTrajectoryArgs& args) {
  Outcome<std::vector<StampedPose>> estimated = ReadTum(args.estimated);
  if (!estimated.ok()) return Fail(estimated.error().message);
  Outcome<std::vector<StampedPose>> truth = ReadTum(args.truth);
  if (!truth.ok()) return Fail(truth.error().message);
  // Checked before the conversion: llround of a huge or NaN value is undefined.
  if (!(args.stamp_tolerance_s >= 0.0 && args.stamp_tolerance_s <= 3600.0)) {
    return Fail("--stamp-tolerance-s must be in [0, 3600]");
  }
  slam::TrajectoryErrorParams params;
  params.stamp_tolerance_us = SecondsToUs(args.stamp_tolerance_s);

  const slam::TrajectoryErrorResult result = slam::EvaluateTrajectory(estimated.value(), truth.value(), params);
  const slam::AssociationResult& association = result.association;
  const std::string line = JsonLine()
                               .Str("metric", "absolute_trajectory_error_se2")
                               .Str("estimated", args.estimated)
                               .Str("truth", args.truth)
                               .Num("stamp_tolerance_s", args.stamp_tolerance_s)
                               .Int("estimated_poses", result.estimated_poses)
                               .Int("truth_poses", result.truth_poses)
                               .Int("matched", static_cast<std::int64_t>(association.pairs.size()))
                               .Int("unmatched", association.unmatched)
                               // Stamps as integer microseconds: exact, as in the TUM files.
                               .Int("first_unmatched_us", association.unmatched > 0 ? association.first_unmatched_time_us : 0)
                               .Int("stamp_offset_us_max", association.stamp_offset_us_max)
                               .Raw("T_truth_estimate", PoseJson(result.T_truth_estimate))
                               .Raw("T_truth_estimate_anchored", PoseJson(result.T_truth_estimate_anchored))
                               .Raw("aligned", FiguresJson(result.aligned))
                               .Raw("anchored", FiguresJson(result.anchored))
                               .Raw("unaligned", FiguresJson(result.unaligned))
                               .Finish();
  std::fputs(line.c_str(), stdout);
  if (association.pairs.empty()) {
    std::fprintf(stderr, "adit: no pose of %s has a pose of %s within %g s\n", args.estimated.c_str(), args.truth.c_str(),
                 args.stamp_tolerance_s);
    return 1;
  }
  if (association.unmatched > 0) {
    std::fprintf(stderr, "adit: %lld poses of %s have no pose of %s within %g s (first at %.6f s)\n",
                 static_cast<long long>(association.unmatched), args.estimated.c_str(), args.truth.c_str(),
                 args.stamp_tolerance_s, UsToSeconds(association.first_unmatched_time_us));
    return 1;
  }
  return 0;
}

}  // namespace adit::cli
