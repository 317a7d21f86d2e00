# The mine simulator: worlds, exact ray casting, sensor, vehicle and fault models. It sees
# base/ and io/ only -- never the estimate -- so it cannot cheat (ARCHITECTURE.md §3).
find_package(PNG REQUIRED)

add_library(adit_sim STATIC
  fault_plan.cc
  floor_plan.cc
  png_image.cc
  random.cc
  sensors.cc
  vehicle_model.cc
  ray_cast.cc
  world.cc
  world_builder.cc
)
target_link_libraries(adit_sim PUBLIC adit_base adit_io Eigen3::Eigen PRIVATE PNG::PNG ZLIB::ZLIB)

# Makes fixtures/worlds/bruceton.png from the SubT tunnel map (fixtures/worlds/bruceton.md).
add_executable(adit_sim_bruceton_raster tools/bruceton_raster.cc)
target_link_libraries(adit_sim_bruceton_raster PRIVATE adit_sim)
