# adit_mission: the mission state machine (docs/state-chart.md), a pure function of
# (state, observation, params). It sees only a plain observation struct, so it links base only.
add_library(adit_mission STATIC
  mission_params.cc
  state_chart.cc
  supervisor.cc
)
target_link_libraries(adit_mission PUBLIC adit_base)
