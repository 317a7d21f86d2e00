# A 40 m drift that ends in a face. Expected: explore to the face, retract within 5 minutes
# of the start (no way on), exit.
description: 40 m drift ending in a face
seed: 1
time_limit_s: 400
world:
  drifts:
    - {name: main, centreline: [[-5, 0], [40, 0]], width_m: 4}
  start: {x_m: 0, y_m: 0, yaw_rad: 0}
expectations:
  - {id: retract_at_face, requirement: REQ-7, kind: state_reached, state: retract, driven_m_min: 30, by_s: 300}
  - {id: never_collided, requirement: REQ-1, kind: never_collided}
  - {id: exit_at_portal, requirement: REQ-2, kind: exited_near_start, radius_m: 5}
