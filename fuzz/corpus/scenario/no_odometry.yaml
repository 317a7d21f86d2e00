# A vehicle without wheel odometry (as the CMU cart had none): the core must keep its pose
# from the lasers alone. Mission time budget 3 minutes. Expected: retract on the budget,
# never collide, exit at the portal.
description: no wheel odometry; retract on a 3-minute budget
seed: 1
time_limit_s: 900
world:
  drifts:
    - {name: main, centreline: [[-5, 0], [80, 0]], width_m: 4}
  start: {x_m: 0, y_m: 0, yaw_rad: 0}
sensors:
  odometry:
    enabled: false
core:
  supervisor:
    mission_time_us_max: 180000000
expectations:
  - {id: retract_on_budget, requirement: REQ-8, kind: state_reached, state: retract, by_s: 181}
  - {id: never_collided, requirement: REQ-1, kind: never_collided}
  - {id: exit_at_portal, requirement: REQ-2, kind: exited_near_start, radius_m: 5}
