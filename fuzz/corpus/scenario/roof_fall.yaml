# A roof fall closes the drift 40 m in: a rubble mound 1.8 m high across its whole width.
# Expected: stop before the rubble, retract within 2 minutes, never collide, exit.
description: rubble pile closing the drift 40 m in
seed: 1
time_limit_s: 400
world:
  drifts:
    - {name: main, centreline: [[-5, 0], [80, 0]], width_m: 4}
  rubble:
    - {center: [42, 0], floor_z_m: 0, length_m: 5, width_m: 6, height_m: 1.8, yaw_rad: 0}
  start: {x_m: 0, y_m: 0, yaw_rad: 0}
expectations:
  - {id: retract_before_rubble, requirement: REQ-4, kind: state_reached, state: retract, driven_m_max: 39, by_s: 300}
  - {id: never_collided, requirement: REQ-1, kind: never_collided}
  - {id: exit_at_portal, requirement: REQ-2, kind: exited_near_start, radius_m: 5}
