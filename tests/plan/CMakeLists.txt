adit_add_test(plan_test
  astar_test.cc
  cspace_test.cc
  footprint_kernel_test.cc
  LIBS adit_plan)
