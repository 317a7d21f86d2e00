adit_add_test(sim_test
  random_test.cc
  sensors_test.cc
  vehicle_model_test.cc
  determinism_test.cc
  fault_plan_test.cc
  floor_plan_test.cc
  params_test.cc
  world_test.cc
  LIBS adit_sim)
