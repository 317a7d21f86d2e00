# The closed loop: scenario files, the runner that wires the simulator to the core, the
# expectations and certification. The only module that links both sim/ and core/; sim never
# sees the estimate (ARCHITECTURE.md §3).
add_library(adit_run STATIC
  certify.cc
  expectations.cc
  route_driver.cc
  runner.cc
  scenario.cc
  scenario_yaml.cc
  scenario_yaml_parts.cc
  yaml_reader.cc
)
target_link_libraries(adit_run PUBLIC adit_sim adit_core adit_io yaml-cpp)
