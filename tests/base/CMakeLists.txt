adit_add_test(base_test
  beam_table_test.cc
  pose2_test.cc
  reason_text_test.cc
  time_test.cc
  LIBS adit_base)
