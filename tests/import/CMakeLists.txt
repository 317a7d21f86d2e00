adit_add_test(import_test
  carmen_fixture_test.cc
  carmen_reader_test.cc
  carmen_time_test.cc
  gzip_test.cc
  LIBS adit_import ZLIB::ZLIB)
