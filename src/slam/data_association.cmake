# adit_data_association: the lazy data-association tree search for loop closures (issue 4
# item 5, docs/data-association.md). Its own library on top of adit_slam (the pose graph
# and its Levenberg-Marquardt on CHOLMOD), included from the top-level CMakeLists.txt;
# paths are relative to this file.
add_library(adit_data_association STATIC
  ${CMAKE_CURRENT_LIST_DIR}/data_association_tree.cc
)
target_link_libraries(adit_data_association PUBLIC adit_slam adit_base Eigen3::Eigen)
