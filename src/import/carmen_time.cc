#include "import/carmen_time.h"

#include <algorithm>
#include <cmath>

namespace adit {
namespace {

// Step 2: marks a longest non-decreasing subsequence of the valid times, by patience
// sorting in O(n log n). upper_bound lets equal times extend a run, so quantised stretches
// stay together. Deterministic: the choice depends on the values alone.
std::vector<bool> KeepLongestNonDecreasing(const std::vector<TimeUs>& time_us, const std::vector<bool>& valid) {
  const std::size_t n = time_us.size();
  std::vector<TimeUs> tail_time;          // tail_time[k]: smallest last time of a run of length k + 1
  std::vector<std::size_t> tail_index;    // the line holding it
  std::vector<std::size_t> previous(n, n);  // line before this one in its best run; n: none
  for (std::size_t i = 0; i < n; ++i) {
    if (!valid[i]) continue;
    const std::size_t k = static_cast<std::size_t>(
        std::upper_bound(tail_time.begin(), tail_time.end(), time_us[i]) - tail_time.begin());
    if (k > 0) previous[i] = tail_index[k - 1];
    if (k == tail_time.size()) {
      tail_time.push_back(time_us[i]);
      tail_index.push_back(i);
    } else {
      tail_time[k] = time_us[i];
      tail_index[k] = i;
    }
  }
  std::vector<bool> kept(n, false);
  if (tail_index.empty()) return kept;
  for (std::size_t i = tail_index.back(); i != n; i = previous[i]) kept[i] = true;
  return kept;
}

}  // namespace

CarmenTimePlan PlanCarmenTimes(const std::vector<CarmenTimedLine>& lines) {
  const std::size_t n = lines.size();
  CarmenTimePlan plan;
  plan.time_us.assign(n, 0);
  plan.repaired.assign(n, true);
  // Step 1.
  std::vector<TimeUs> raw_us(n, 0);
  std::vector<bool> valid(n, false);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = lines[i].ipc_time_s;
    valid[i] = std::isfinite(t) && t > 0.0 && t < kCarmenMaxValidTimeS;
    if (valid[i]) raw_us[i] = SecondsToUs(t);
  }
  // Step 2.
  const std::vector<bool> kept = KeepLongestNonDecreasing(raw_us, valid);
  std::size_t first_kept = n;
  bool have_kept = false;
  TimeUs last_kept_us = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!kept[i]) continue;
    ++plan.kept;
    if (!have_kept || raw_us[i] > last_kept_us) ++plan.distinct;
    if (!have_kept) first_kept = i;
    have_kept = true;
    last_kept_us = raw_us[i];
  }
  // Step 3.
  const bool mostly_invalid = 2 * plan.kept < static_cast<std::int64_t>(n);
  const bool quantised = plan.distinct * kCarmenMaxLinesPerTick < plan.kept;
  if (n > 0 && (mostly_invalid || quantised)) {
    plan.source = TimeSource::kLineOrder;
    for (std::size_t i = 0; i < n; ++i) plan.time_us[i] = lines[i].line * kCarmenLineOrderUsPerLine;
    plan.repairs = static_cast<std::int64_t>(n);
    return plan;
  }
  // Step 4.
  TimeUs current_us = first_kept < n ? raw_us[first_kept] : 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (kept[i]) current_us = raw_us[i];
    plan.time_us[i] = current_us;
    // A line left out of the run whose neighbour's time equals its own is not changed.
    plan.repaired[i] = !valid[i] || raw_us[i] != current_us;
    if (plan.repaired[i]) ++plan.repairs;
  }
  return plan;
}

}  // namespace adit
