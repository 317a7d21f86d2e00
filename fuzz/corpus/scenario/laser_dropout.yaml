# The horizontal laser goes silent for 5 s, 30 s into the mission. Expected: blocked
# within 1.2 s of the silence (the 1 s watchdog), back to work when the laser returns,
# retract on the 40 m distance budget, never collide, exit.
description: horizontal laser silent from 30 to 35 s
seed: 1
time_limit_s: 900
world:
  drifts:
    - {name: main, centreline: [[-5, 0], [80, 0]], width_m: 4}
  start: {x_m: 0, y_m: 0, yaw_rad: 0}
faults:
  laser_dropouts:
    - {sensor: horizontal, begin_s: 30, end_s: 35}
core:
  supervisor:
    mission_distance_m_max: 40
expectations:
  - {id: blocked_on_silence, requirement: REQ-9, kind: state_reached, state: blocked, by_s: 31.2}
  - {id: retract_on_budget, requirement: REQ-8, kind: state_reached, state: retract, driven_m_min: 39, driven_m_max: 42}
  - {id: never_collided, requirement: REQ-1, kind: never_collided}
  - {id: exit_at_portal, requirement: REQ-2, kind: exited_near_start, radius_m: 5}
