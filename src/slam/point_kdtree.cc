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

namespace {

// (p - q).squaredNorm() of Eigen, written out: the same two differences, squares and sum.
inline double Distance2(const double* p_m, const Eigen::Vector2d& q_m) {
  const double dx = p_m[0] - q_m.x();
  const double dy = p_m[1] - q_m.y();
  return dx * dx + dy * dy;
}

}  // namespace

PointKdTree::PointKdTree(const std::vector<Eigen::Vector2d>& points_m) : nodes_(points_m.size()) {
  for (std::size_t i = 0; i < points_m.size(); ++i) {
    nodes_[i] = Node{{points_m[i].x(), points_m[i].y()}, static_cast<int>(i), 0};
  }
  Build(0, static_cast<int>(nodes_.size()));
  slot_.resize(nodes_.size());
  for (std::size_t i = 0; i < nodes_.size(); ++i) slot_[nodes_[i].id] = static_cast<int>(i);
}

void PointKdTree::Build(int lo, int hi) {  // step 1
  if (hi - lo <= kLeafSize) return;
  double min_x = nodes_[lo].xy_m[0], min_y = nodes_[lo].xy_m[1];
  double max_x = min_x, max_y = min_y;
  for (int i = lo + 1; i < hi; ++i) {
    min_x = std::min(min_x, nodes_[i].xy_m[0]);
    min_y = std::min(min_y, nodes_[i].xy_m[1]);
    max_x = std::max(max_x, nodes_[i].xy_m[0]);
    max_y = std::max(max_y, nodes_[i].xy_m[1]);
  }
  const int axis = (max_x - min_x >= max_y - min_y) ? 0 : 1;
  const int mid = lo + (hi - lo) / 2;
  // The comparator is a total order, so the median and the sides are the same whatever
  // nth_element does: the nodes are partitioned in place.
  std::nth_element(nodes_.begin() + lo, nodes_.begin() + mid, nodes_.begin() + hi,
                   [axis](const Node& a, const Node& b) {
                     const double ca = a.xy_m[axis];
                     const double cb = b.xy_m[axis];
                     return ca < cb || (ca == cb && a.id < b.id);
                   });
  nodes_[mid].axis = axis;
  Build(lo, mid);
  Build(mid + 1, hi);
}

void PointKdTree::Search(int lo, int hi, const Eigen::Vector2d& query_m, Best* best) const {
  // The near side by recursion, the far side as the loop (SearchNearest's form): the same
  // visits in the same order as the two-call recursion, without the second call.
  for (;;) {
    if (hi - lo <= kLeafSize) {
      for (int i = lo; i < hi; ++i) best->Offer(nodes_[i].id, Distance2(nodes_[i].xy_m, query_m));
      return;
    }
    const int mid = lo + (hi - lo) / 2;  // step 2
    const Node& node = nodes_[mid];
    best->Offer(node.id, Distance2(node.xy_m, query_m));
    const double diff_m = query_m[node.axis] - node.xy_m[node.axis];
    if (diff_m < 0.0) {
      Search(lo, mid, query_m, best);
      lo = mid + 1;
    } else {
      Search(mid + 1, hi, query_m, best);
      hi = mid;
    }
    if (diff_m * diff_m > best->bound2_m2) return;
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
      for (int i = lo; i < hi; ++i) OfferNearest(nodes_[i].id, Distance2(nodes_[i].xy_m, query_m), best);
      return;
    }
    const int mid = lo + (hi - lo) / 2;
    const Node& node = nodes_[mid];
    OfferNearest(node.id, Distance2(node.xy_m, query_m), best);
    const double diff_m = query_m[node.axis] - node.xy_m[node.axis];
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
    OfferNearest(hint_index, Distance2(nodes_[slot_[hint_index]].xy_m, query_m), &best);
  }
  SearchNearest(0, static_cast<int>(nodes_.size()), query_m, &best);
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
      best.Offer(index, Distance2(nodes_[slot_[index]].xy_m, query_m));
    }
  }
  Search(0, static_cast<int>(nodes_.size()), query_m, &best);
  for (int i = 0; i < best.count; ++i) out[i] = best.items[i];
  if (best.count == 0 && k >= 1) out[0] = PointNeighbor{};
  return best.count;
}

}  // namespace adit
