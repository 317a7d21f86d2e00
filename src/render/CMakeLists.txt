# Pictures (issue 6): the CPU raster of 2-D maps (golden-testable bytes), OSMesa views of
# clouds and meshes (osmesa_context.cc is the only file with GL headers), the PLY and PGM
# readers `adit render` uses, and the mission report.
add_library(adit_render STATIC
  camera.cc
  chart.cc
  map_raster.cc
  osmesa_context.cc
  overlay.cc
  pgm_reader.cc
  ply_reader.cc
  png_rgb.cc
  report.cc
  report_io.cc
  scene.cc
  sha256.cc
  tiny_font.cc
  trace_digest.cc
  view_render.cc
)
find_package(PNG REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)  # sha256.cc only
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
target_link_libraries(adit_render
  PUBLIC adit_io adit_terrain adit_plan Eigen3::Eigen
  PRIVATE PNG::PNG PkgConfig::OSMESA OpenSSL::Crypto)

# Fuzz targets of the readers here (docs/fuzzing.md; fuzz/CMakeLists.txt has no render
# hook, so they are declared next to the library they fuzz).
if(ADIT_FUZZ)
  foreach(name render_ply render_pgm render_trace)
    add_executable(${name}_fuzz ${PROJECT_SOURCE_DIR}/fuzz/${name}_fuzz.cc)
    target_include_directories(${name}_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/fuzz)
    target_link_libraries(${name}_fuzz PRIVATE adit_render)
    target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
    # Next to fuzz/'s targets, where ci/test.sh runs every *_fuzz it finds.
    set_target_properties(${name}_fuzz PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
  endforeach()
endif()
