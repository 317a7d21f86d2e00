adit_add_test(render_test
  map_raster_test.cc
  sha256_test.cc
  view_render_test.cc
  LIBS adit_render)
