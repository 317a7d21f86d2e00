# The roof drops to 0.9 m (the vehicle is 1.0 m tall) 40 m in, below the horizontal laser's
# view (it scans at 0.5 m). Expected: retract before the low roof, never collide, exit.
description: roof at 0.9 m from 40 to 46 m in; vehicle 1.0 m tall
seed: 1
time_limit_s: 900
world:
  drifts:
    - {name: main, centreline: [[-5, 0], [80, 0]], width_m: 4}
  low_ceilings:
    - {polygon: [[40, -2.5], [46, -2.5], [46, 2.5], [40, 2.5]], ceiling_z_m: 0.9}
  start: {x_m: 0, y_m: 0, yaw_rad: 0}
expectations:
  - {id: retract_before_low_roof, requirement: REQ-4, kind: state_reached, state: retract, driven_m_max: 38}
  - {id: never_collided, requirement: REQ-1, kind: never_collided}
  - {id: exit_at_portal, requirement: REQ-2, kind: exited_near_start, radius_m: 5}
