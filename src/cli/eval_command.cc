// `adit eval relations TRAJECTORY RELATIONS [--max-duration-s S]`: the Kümmerle et al. 2009
// relative-error metric (slam/relations_eval.h) of a TUM trajectory against a relations file,
// printed as one JSON line. Exit 1 when a relation's stamp has no pose in the trajectory (the
// figures are still printed, with the count), so a script cannot miss a partial evaluation.
#include <cstdio>
#include <string>

#include "cli/commands.h"
#include "io/file.h"
#include "io/json_writer.h"
#include "io/map_writers.h"
#include "slam/relations_eval.h"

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

}  // namespace adit::cli
