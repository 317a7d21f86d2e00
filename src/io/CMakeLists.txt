add_library(adit_io STATIC
  crc32c.cc
  file.cc
  json_writer.cc
  params_yaml.cc
  text_fields.cc
  trace_writer.cc
  frame_log_format.cc
  frame_log_reader.cc
  frame_log_writer.cc
  frame_validate.cc
  map_writers.cc
)
find_package(PNG REQUIRED)
target_link_libraries(adit_io PUBLIC adit_base PRIVATE yaml-cpp PNG::PNG)
