#include "slam/relations_eval.h"
#include "io/text_fields.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <optional>

namespace adit::slam {
namespace {

constexpr double kDegPerRad = 57.29577951308232;

// The pose whose stamp is nearest `time_us` within the tolerance (step 1), by binary search.
std::optional<Pose2> PoseAt(const std::vector<StampedPose>& sorted, TimeUs time_us, TimeUs tolerance_us) {
  auto it = std::lower_bound(sorted.begin(), sorted.end(), time_us,
                             [](const StampedPose& p, TimeUs t) { return p.time_us < t; });
  const StampedPose* best = nullptr;
  if (it != sorted.end()) best = &*it;
  if (it != sorted.begin()) {
    const StampedPose* before = &*(it - 1);
    if (best == nullptr || time_us - before->time_us < best->time_us - time_us) best = before;
  }
  if (best == nullptr || std::llabs(best->time_us - time_us) > tolerance_us) return std::nullopt;
  return best->T_map_base;
}

ErrorStats Stats(const std::vector<double>& values) {
  ErrorStats stats;
  if (values.empty()) return stats;
  double sum = 0.0;
  for (double v : values) {
    sum += v;
    stats.max = std::max(stats.max, v);
  }
  stats.mean = sum / static_cast<double>(values.size());
  double squares = 0.0;
  for (double v : values) squares += (v - stats.mean) * (v - stats.mean);
  stats.std = std::sqrt(squares / static_cast<double>(values.size()));
  return stats;
}

}  // namespace

Outcome<std::vector<Relation>> ParseRelations(std::string_view text, const std::string& name) {
  std::vector<Relation> relations;
  std::int64_t line_number = 0;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    const std::vector<std::string_view> words = SplitWords(text.substr(start, end - start));
    start = end + 1;
    ++line_number;
    if (words.empty() || words[0][0] == '#') continue;
    const std::string where = name + ":" + std::to_string(line_number) + ": ";
    if (words.size() != 8) {
      return Error{where + "expected 8 fields (t1 t2 x y z roll pitch yaw), got " + std::to_string(words.size())};
    }
    double v[8];
    for (int i = 0; i < 8; ++i) {
      if (!ParseFiniteDouble(words[i], &v[i])) return Error{where + "field " + std::to_string(i + 1) + " is not a finite number"};
    }
    relations.push_back({SecondsToUs(v[0]), SecondsToUs(v[1]), Pose2{v[2], v[3], v[7]}, line_number});
  }
  return relations;
}

RelationsEvalResult EvaluateRelations(const std::vector<StampedPose>& trajectory,
                                      const std::vector<Relation>& relations,
                                      const RelationsEvalParams& params) {
  std::vector<StampedPose> sorted = trajectory;
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const StampedPose& a, const StampedPose& b) { return a.time_us < b.time_us; });
  RelationsEvalResult result;
  result.relations_total = static_cast<std::int64_t>(relations.size());
  std::vector<double> translation_m;
  std::vector<double> rotation_deg;
  for (const Relation& relation : relations) {
    if (params.duration_us_max > 0 && std::llabs(relation.t2_us - relation.t1_us) > params.duration_us_max) continue;
    ++result.relations_selected;
    const std::optional<Pose2> pose_1 = PoseAt(sorted, relation.t1_us, params.stamp_tolerance_us);
    const std::optional<Pose2> pose_2 = PoseAt(sorted, relation.t2_us, params.stamp_tolerance_us);
    if (!pose_1 || !pose_2) {
      ++result.relations_missing;
      if (result.first_missing_line == 0) result.first_missing_line = relation.line;
      continue;
    }
    // Step 2: error = z^-1 * Between(est(t1), est(t2)).
    const Pose2 error = Between(relation.T_1_2, Between(*pose_1, *pose_2));
    translation_m.push_back(std::hypot(error.x_m, error.y_m));             // step 3
    rotation_deg.push_back(std::abs(WrapAngle(error.yaw_rad)) * kDegPerRad);
  }
  result.relations_evaluated = static_cast<std::int64_t>(translation_m.size());
  result.translation_m = Stats(translation_m);  // step 4
  result.rotation_deg = Stats(rotation_deg);
  return result;
}

}  // namespace adit::slam
