# Pose graph tests (src/slam pose graph files). The scan matcher's tests have their own
# list, tests/slam/scan_matching_tests.cmake.
adit_add_test(pose_graph_test
  chordal_init_test.cc
  pose_graph_io_test.cc
  pose_graph_optimizer_test.cc
  pose_graph_test.cc
  sparse_cholesky_test.cc
  LIBS adit_slam)
# 2-D SLAM (slam2d, local maps, loop closure, occupancy grid) and the relations metric.
adit_add_test(slam2d_test
  loop_closure_test.cc
  relations_eval_test.cc
  slam2d_test.cc
  LIBS adit_slam)
# Robust optimisation (Dynamic Covariance Scaling) against false loop closures.
adit_add_test(robust_optimizer_test
  robust_optimizer_test.cc
  LIBS adit_slam)
# Scan-level refinement after 2-D SLAM (`adit map --refine-scans`): a two-pass ring.
adit_add_test(scan_refinement_test
  scan_refinement_test.cc
  LIBS adit_slam)
# Absolute trajectory error (ATE) against ground truth (`adit eval trajectory`).
adit_add_test(trajectory_error_test
  trajectory_error_test.cc
  LIBS adit_slam)
# The correlative search's branch and bound against the exhaustive search.
adit_add_test(correlative_search_test
  correlative_search_test.cc
  LIBS adit_scan_matching)
