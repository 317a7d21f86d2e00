#include "import/imported_log.h"

#include <algorithm>
#include <numeric>

namespace adit {

const char* TimeSourceName(TimeSource source) {
  switch (source) {
    case TimeSource::kRecorded: return "recorded";
    case TimeSource::kLineOrder: return "line_order";
  }
  return "unknown";
}

void SortFramesByTime(std::vector<Frame>* frames) {
  const auto by_time = [](const Frame& a, const Frame& b) { return a.time_us < b.time_us; };
  if (std::is_sorted(frames->begin(), frames->end(), by_time)) return;
  std::vector<std::size_t> order(frames->size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [frames](std::size_t a, std::size_t b) { return (*frames)[a].time_us < (*frames)[b].time_us; });
  std::vector<Frame> sorted;
  sorted.reserve(frames->size());
  for (std::size_t i : order) sorted.push_back(std::move((*frames)[i]));
  frames->swap(sorted);
}

}  // namespace adit
