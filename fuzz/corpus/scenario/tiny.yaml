# The smallest closed-loop scenario, for tests/run: a 40 m dead-end drift, a 60 s mission
# budget, so the core explores, scans, retracts along its breadcrumbs and exits.
description: a 40 m straight dead-end drift; mission time budget 60 s
seed: 1
time_limit_s: 150
world:
  drifts:
    - name: main
      centreline: [[-5, 0], [40, 0]]
      width_m: 4
  start: {x_m: 0, y_m: 0, yaw_rad: 0}
core:
  supervisor:
    mission_time_us_max: 60000000
expectations:
  - id: no_collision
    requirement: REQ-1
    kind: never_collided
  - id: exit_at_start
    requirement: REQ-2
    kind: exited_near_start
    radius_m: 5
  - id: scans
    kind: state_reached
    state: scan
    by_s: 30
