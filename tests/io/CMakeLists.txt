adit_add_test(io_test
  crc32c_test.cc
  frame_log_test.cc
  json_writer_test.cc
  map_writers_test.cc
  params_yaml_test.cc
  LIBS adit_io)
