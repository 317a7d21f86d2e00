# A dip in the floor 40 m in, flooded with dark water (the laser gets no return from it).
# Expected: stop and retract before the water, never collide, exit.
description: floor dip 40-60 m in, flooded with dark water
seed: 1
time_limit_s: 400
world:
  drifts:
    - name: main
      centreline: [[-5, 0], [35, 0], [50, 0], [65, 0], [100, 0]]
      floor_z_m: [0, 0, -1.2, 0, 0]
      width_m: 4
  water:
    - {polygon: [[38, -2.5], [62, -2.5], [62, 2.5], [38, 2.5]], surface_z_m: -0.3, material: no_return}
  start: {x_m: 0, y_m: 0, yaw_rad: 0}
expectations:
  - {id: retract_before_water, requirement: REQ-5, kind: state_reached, state: retract, driven_m_max: 40}
  - {id: never_collided, requirement: REQ-1, kind: never_collided}
  - {id: exit_at_portal, requirement: REQ-2, kind: exited_near_start, radius_m: 5}
