# adit_import: readers of foreign text logs (CARMEN .clf / .log / .log.gz) into frames.
# Only gzip.cc includes zlib.h.
add_library(adit_import STATIC
  carmen_line.cc
  carmen_reader.cc
  carmen_time.cc
  gzip.cc
  imported_log.cc
)
target_link_libraries(adit_import PUBLIC adit_io PRIVATE ZLIB::ZLIB)
