# Robustness of loop-closure acceptance (issue 4): the lazy data-association tree and DCS on
# the RRR graphs and on Manhattan with seeded false loops. An evaluation run by hand, not a
# Google benchmark; figures in docs/data-association.md. Paths relative to this file.
if(TARGET adit_data_association)
  add_executable(data_association_eval ${CMAKE_CURRENT_LIST_DIR}/data_association_eval.cc)
  target_link_libraries(data_association_eval PRIVATE adit_data_association adit_slam adit_sim)
  target_compile_definitions(data_association_eval PRIVATE ADIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
