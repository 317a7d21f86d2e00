add_library(adit_io STATIC
  crc32c.cc
  file.cc
  frame_log_format.cc
  frame_log_reader.cc
  frame_log_writer.cc
  frame_validate.cc
)
target_link_libraries(adit_io PUBLIC adit_base)
