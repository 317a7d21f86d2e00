# A methane pocket 60 m into a drift (3 % at its centre, sigma 10 m: 1.5 % about 12 m before
# it). Expected: retract when the reading reaches 1.5 %, never reach the 2 % abort level,
# drive out and exit.
description: methane pocket 60 m in; retract at 1.5 %, exit
seed: 1
time_limit_s: 900
world:
  drifts:
    - {name: main, centreline: [[-5, 0], [120, 0]], width_m: 4}
  start: {x_m: 0, y_m: 0, yaw_rad: 0}
sensors:
  gas:
    field:
      pockets:
        - {center: [60, 0], sigma_m: 10, ch4_peak_pct: 3.0}
expectations:
  - {id: retract_on_methane, requirement: REQ-3, kind: state_reached, state: retract, driven_m_min: 40, driven_m_max: 52}
  - {id: no_abort, requirement: REQ-3, kind: state_never, state: aborted}
  - {id: never_collided, requirement: REQ-1, kind: never_collided}
  - {id: exit_at_portal, requirement: REQ-2, kind: exited_near_start, radius_m: 5}
