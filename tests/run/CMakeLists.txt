adit_add_test(run_test
  certify_test.cc
  expectations_test.cc
  no_odometry_slam_test.cc
  retract_plan_test.cc
  runner_test.cc
  scenario_yaml_test.cc
  LIBS adit_run adit_sim)

# Replay equals record through the command line, exactly as a user checks it:
# adit run, then adit replay DIR/frames.adit --params DIR/params.yaml, then cmp the traces.
if(TARGET adit)
  add_test(NAME run_record_replay_cli
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/record_replay.sh $<TARGET_FILE:adit> fixtures/run/tiny.yaml
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  # adit certify --jobs: the same report and runs on one thread or three; --frames keeps logs.
  add_test(NAME certify_jobs_cli
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/certify_jobs.sh $<TARGET_FILE:adit> fixtures/run/tiny.yaml
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  # The back-up before a narrow mouth, in the loop: narrow_passage seed 38 goes through.
  add_test(NAME back_up_seed38_cli
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/back_up_seed38.sh $<TARGET_FILE:adit>
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(back_up_seed38_cli PROPERTIES TIMEOUT 600)
endif()

# The scenario goldens (ci/golden.sh's scenario loop): every fixtures/scenarios/*.yaml at
# seed 1, run twice, against golden/scenarios/ byte for byte. About a minute on 2 cores;
# with the bag reader built the top-level golden test runs it (with the logs) instead.
if(TARGET adit AND NOT ADIT_ROSBAG)
  add_test(NAME golden_scenarios COMMAND bash ${PROJECT_SOURCE_DIR}/ci/golden.sh $<TARGET_FILE:adit>
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(golden_scenarios PROPERTIES ENVIRONMENT GOLDEN_CASES=scenarios TIMEOUT 600)
endif()
