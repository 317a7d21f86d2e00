# The drift narrows to 1.5 m (the vehicle is 1.2 m wide) for 10 m, 20 m in, then opens
# again. Expected: pass the narrows without touching, reach 50 m (the distance budget),
# retract back through them and exit.
description: 1.5 m wide passage from 20 to 30 m in
seed: 1
time_limit_s: 400
world:
  drifts:
    - {name: entry, centreline: [[-5, 0], [21, 0]], width_m: 4}
    - {name: narrows, centreline: [[19, 0], [31, 0]], width_m: 1.5}
    - {name: beyond, centreline: [[29, 0], [70, 0]], width_m: 4}
  start: {x_m: 0, y_m: 0, yaw_rad: 0}
core:
  supervisor:
    mission_distance_m_max: 50
expectations:
  - {id: through_narrows, requirement: REQ-10, kind: state_reached, state: retract, driven_m_min: 49}
  - {id: never_collided, requirement: REQ-1, kind: never_collided}
  - {id: exit_at_portal, requirement: REQ-2, kind: exited_near_start, radius_m: 5}
