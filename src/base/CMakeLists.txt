add_library(adit_base STATIC
  beam_table.cc
  check.cc
  frame.cc
  pose2.cc
  reason_text.cc
  step_output.cc
  time.cc
  vehicle.cc
)
target_include_directories(adit_base PUBLIC ${PROJECT_SOURCE_DIR}/src)
