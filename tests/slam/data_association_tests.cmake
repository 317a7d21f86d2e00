# Lazy data-association tree (src/slam/data_association.cmake). Included from
# tests/CMakeLists.txt after adit_add_test is defined; paths are relative to this file.
if(TARGET adit_data_association)
  adit_add_test(data_association_tree_test
    ${CMAKE_CURRENT_LIST_DIR}/data_association_tree_test.cc
    LIBS adit_data_association)
endif()
