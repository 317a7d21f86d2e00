// A static 2-D k-d tree over a point cloud, for the scan matcher's closest-point queries.
//
// Source: J. L. Bentley, "Multidimensional binary search trees used for associative
// searching", CACM 18(9), 1975; the build splits at the median of the wider axis.
//   1. Build: recursively nth_element the points on the wider axis of their bounding box;
//      ranges of at most kLeafSize points stay leaves.
//   2. Query: descend to the query's side first, visit the far side only if the splitting
//      line is no farther than the best distance so far.
//
// Ties are broken by the point's index in the input cloud (smaller wins), and the build's
// comparator is a total order (coordinate, then index), so a query's answer does not depend
// on the standard library's nth_element: results are the same on every compiler.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace adit {

struct PointNeighbor {
  int index = -1;             // index into the input cloud; -1 if none
  double distance2_m2 = 0.0;  // squared distance to the query
};

class PointKdTree {
 public:
  explicit PointKdTree(const std::vector<Eigen::Vector2d>& points_m);

  // The nearest point within sqrt(distance2_m2_max) of `query_m`, or index -1.
  PointNeighbor Nearest(const Eigen::Vector2d& query_m, double distance2_m2_max) const;

  // The same answer, found faster from a hint: an input index (or -1) likely to be near the
  // query -- ICP's closest point of the previous iteration. Within the bound, the hint's
  // distance starts the search as the best so far, so most of the tree is pruned at once;
  // the answer is still the exact nearest by (distance, index).
  PointNeighbor Nearest(const Eigen::Vector2d& query_m, double distance2_m2_max, int hint_index) const;

  // Up to `k` (<= kMaxK) nearest points within sqrt(distance2_m2_max), nearest first;
  // returns how many were written to `out`.
  int KNearest(const Eigen::Vector2d& query_m, int k, double distance2_m2_max,
               PointNeighbor* out) const;

  // The same answer, found faster from hints: input indices (any, repeats and out-of-range
  // ones ignored) likely to be among the answer -- a point's neighbours in beam order. They
  // are offered first, so the search starts with a tight bound.
  int KNearest(const Eigen::Vector2d& query_m, int k, double distance2_m2_max, const int* hints,
               int hint_count, PointNeighbor* out) const;

  static constexpr int kMaxK = 16;

 private:
  static constexpr int kLeafSize = 6;
  struct Best;  // a bounded, sorted list of candidates

  void Build(int lo, int hi);
  void Search(int lo, int hi, const Eigen::Vector2d& query_m, Best* best) const;
  // Search for k = 1: no sorted list, the far side of a node as a loop.
  void SearchNearest(int lo, int hi, const Eigen::Vector2d& query_m, PointNeighbor* best) const;

  // One tree-order point with what a query reads next to it, packed so that a visit touches
  // one cache line instead of three arrays.
  struct Node {
    double xy_m[2];  // the point
    int id;          // its input index
    int axis;        // split axis of the node whose median is here
  };

  std::vector<Node> nodes_;  // in tree order
  std::vector<int> slot_;    // tree-order position of each input index
};

}  // namespace adit
