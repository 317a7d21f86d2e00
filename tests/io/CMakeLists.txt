adit_add_test(io_test
  crc32c_test.cc
  frame_log_test.cc
  LIBS adit_io)
