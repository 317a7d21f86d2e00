# Render tests (issue 6): the CPU raster's golden PNG bytes (golden/render/), OSMesa views
# of known models, camera and model errors, the PLY/PGM readers, SHA-256 and the report.
adit_add_test(render_test
  map_raster_test.cc
  readers_test.cc
  report_test.cc
  sha256_test.cc
  view_render_test.cc
  LIBS adit_render)
