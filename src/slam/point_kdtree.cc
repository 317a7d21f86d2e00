#include "slam/point_kdtree.h"

#include <algorithm>
#include <limits>
#include <numeric>

#include "base/check.h"

namespace adit {

// The k best candidates so far, sorted by (distance, index): the explicit total order that
// makes equidistant answers the same whatever the tree's shape.
struct PointKdTree::Best {
  int k = 1;
  int count = 0;
  double bound2_m2 = 0.0;  // a candidate must be at most this far (squared)
  PointNeighbor items[kMaxK];

  void Offer(int index, double distance2_m2) {
    if (distance2_m2 > bound2_m2) return;
    if (count == k) {
      const PointNeighbor& worst = items[k - 1];
      if (distance2_m2 > worst.distance2_m2 ||
          (distance2_m2 == worst.distance2_m2 && index > worst.index)) {
        return;
      }
    }
    // A hinted point is offered again by the search: keep it once.
    for (int j = 0; j < count; ++j) {
      if (items[j].index == index) return;
    }
    if (count < k) ++count;
    int slot = count - 1;
    while (slot > 0 && (items[slot - 1].distance2_m2 > distance2_m2 ||
                        (items[slot - 1].distance2_m2 == distance2_m2 &&
                         items[slot - 1].index > index))) {
      items[slot] = items[slot - 1];
      --slot;
    }
    items[slot] = PointNeighbor{index, distance2_m2};
    if (count == k) bound2_m2 = items[k - 1].distance2_m2;
  }
};

PointKdTree::PointKdTree(const std::vector<Eigen::Vector2d>& points_m)
    : points_m_(points_m), ids_(points_m.size()), axis_(points_m.size(), 0) {
  std::iota(ids_.begin(), ids_.end(), 0);
  Build(0, static_cast<int>(points_m_.size()));
  slot_.resize(ids_.size());
  for (std::size_t i = 0; i < ids_.size(); ++i) slot_[ids_[i]] = static_cast<int>(i);
}

void PointKdTree::Build(int lo, int hi) {  // step 1
  if (hi - lo <= kLeafSize) return;
  Eigen::Vector2d min_m = points_m_[lo];
  Eigen::Vector2d max_m = points_m_[lo];
  for (int i = lo + 1; i < hi; ++i) {
    min_m = min_m.cwiseMin(points_m_[i]);
    max_m = max_m.cwiseMax(points_m_[i]);
  }
  const int axis = (max_m.x() - min_m.x() >= max_m.y() - min_m.y()) ? 0 : 1;
  // Sort an index permutation, then apply it to points and ids together.
  std::vector<int> order(hi - lo);
  std::iota(order.begin(), order.end(), lo);
  const int mid = lo + (hi - lo) / 2;
  std::nth_element(order.begin(), order.begin() + (mid - lo), order.end(), [&](int a, int b) {
    const double ca = points_m_[a][axis];
    const double cb = points_m_[b][axis];
    return ca < cb || (ca == cb && ids_[a] < ids_[b]);
  });
  std::vector<Eigen::Vector2d> points_m(hi - lo);
  std::vector<int> ids(hi - lo);
  for (int i = 0; i < hi - lo; ++i) {
    points_m[i] = points_m_[order[i]];
    ids[i] = ids_[order[i]];
  }
  std::copy(points_m.begin(), points_m.end(), points_m_.begin() + lo);
  std::copy(ids.begin(), ids.end(), ids_.begin() + lo);
  axis_[mid] = static_cast<unsigned char>(axis);
  Build(lo, mid);
  Build(mid + 1, hi);
}

void PointKdTree::Search(int lo, int hi, const Eigen::Vector2d& query_m, Best* best) const {
  if (hi - lo <= kLeafSize) {
    for (int i = lo; i < hi; ++i) best->Offer(ids_[i], (points_m_[i] - query_m).squaredNorm());
    return;
  }
  const int mid = lo + (hi - lo) / 2;  // step 2
  const int axis = axis_[mid];
  best->Offer(ids_[mid], (points_m_[mid] - query_m).squaredNorm());
  const double diff_m = query_m[axis] - points_m_[mid][axis];
  if (diff_m < 0.0) {
    Search(lo, mid, query_m, best);
    if (diff_m * diff_m <= best->bound2_m2) Search(mid + 1, hi, query_m, best);
  } else {
    Search(mid + 1, hi, query_m, best);
    if (diff_m * diff_m <= best->bound2_m2) Search(lo, mid, query_m, best);
  }
}

namespace {

// Best::Offer for k = 1. `best` starts at (no index, the bound): a candidate at exactly the
// bound is accepted, as Offer accepts it while the list is empty.
constexpr int kNoIndex = std::numeric_limits<int>::max();

inline void OfferNearest(int index, double distance2_m2, PointNeighbor* best) {
  if (distance2_m2 < best->distance2_m2 || (distance2_m2 == best->distance2_m2 && index < best->index)) {
    best->index = index;
    best->distance2_m2 = distance2_m2;
  }
}

}  // namespace

void PointKdTree::SearchNearest(int lo, int hi, const Eigen::Vector2d& query_m, PointNeighbor* best) const {
  // The same visit order and pruning test as Search; the answer is the minimum of the total
  // order (distance, index) within the bound either way.
  for (;;) {
    if (hi - lo <= kLeafSize) {
      for (int i = lo; i < hi; ++i) OfferNearest(ids_[i], (points_m_[i] - query_m).squaredNorm(), best);
      return;
    }
    const int mid = lo + (hi - lo) / 2;
    const int axis = axis_[mid];
    OfferNearest(ids_[mid], (points_m_[mid] - query_m).squaredNorm(), best);
    const double diff_m = query_m[axis] - points_m_[mid][axis];
    if (diff_m < 0.0) {
      SearchNearest(lo, mid, query_m, best);
      lo = mid + 1;
    } else {
      SearchNearest(mid + 1, hi, query_m, best);
      hi = mid;
    }
    if (diff_m * diff_m > best->distance2_m2) return;
  }
}

PointNeighbor PointKdTree::Nearest(const Eigen::Vector2d& query_m, double distance2_m2_max) const {
  return Nearest(query_m, distance2_m2_max, -1);
}

PointNeighbor PointKdTree::Nearest(const Eigen::Vector2d& query_m, double distance2_m2_max, int hint_index) const {
  PointNeighbor best{kNoIndex, distance2_m2_max};
  if (hint_index >= 0 && hint_index < static_cast<int>(slot_.size())) {
    OfferNearest(hint_index, (points_m_[slot_[hint_index]] - query_m).squaredNorm(), &best);
  }
  SearchNearest(0, static_cast<int>(points_m_.size()), query_m, &best);
  if (best.index == kNoIndex) return PointNeighbor{};
  return best;
}

int PointKdTree::KNearest(const Eigen::Vector2d& query_m, int k, double distance2_m2_max,
                          PointNeighbor* out) const {
  return KNearest(query_m, k, distance2_m2_max, nullptr, 0, out);
}

int PointKdTree::KNearest(const Eigen::Vector2d& query_m, int k, double distance2_m2_max, const int* hints,
                          int hint_count, PointNeighbor* out) const {
  ADIT_CHECK(k >= 1 && k <= kMaxK);
  Best best;
  best.k = k;
  best.bound2_m2 = distance2_m2_max;
  // The k best by (distance, index) do not depend on the order of the offers.
  for (int h = 0; h < hint_count; ++h) {
    const int index = hints[h];
    if (index >= 0 && index < static_cast<int>(slot_.size())) {
      best.Offer(index, (points_m_[slot_[index]] - query_m).squaredNorm());
    }
  }
  Search(0, static_cast<int>(points_m_.size()), query_m, &best);
  for (int i = 0; i < best.count; ++i) out[i] = best.items[i];
  if (best.count == 0 && k >= 1) out[0] = PointNeighbor{};
  return best.count;
}

}  // namespace adit
