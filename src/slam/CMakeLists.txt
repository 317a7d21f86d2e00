# 2-D pose graphs: model, g2o/TORO text, sparse Cholesky (CHOLMOD), Levenberg-Marquardt,
# chordal initialisation. sparse_cholesky.cc is the only file that includes cholmod.h.
find_library(CHOLMOD_LIB cholmod REQUIRED)
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATHS /usr/include/suitesparse REQUIRED)

add_library(adit_slam STATIC
  chordal_init.cc
  local_map.cc
  loop_closure.cc
  occupancy_grid.cc
  pose_graph.cc
  pose_graph_io.cc
  pose_graph_optimizer.cc
  robust_optimizer.cc
  scan_refinement.cc
  relations_eval.cc
  slam2d.cc
  trajectory_error.cc
  sparse_cholesky.cc
)
# adit_scan_matching: 2-D SLAM (slam2d.cc, loop_closure.cc) matches scans and local maps.
target_link_libraries(adit_slam PUBLIC adit_base adit_io adit_scan_matching Eigen3::Eigen PRIVATE ${CHOLMOD_LIB})
# Private: no other file may see cholmod.h.
target_include_directories(adit_slam PRIVATE ${CHOLMOD_INCLUDE_DIR})
