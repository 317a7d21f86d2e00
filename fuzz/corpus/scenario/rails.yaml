# A rail haulage drift: 0.9 m gauge track down the middle of a 4 m drift for 80 m. The
# vehicle (1.0 m track) must straddle or avoid the rails; expected: wheels on rails for at
# most 10 % of the distance, no collision, retract on the distance budget (60 m) and exit.
description: 80 m drift with a rail track down the middle
seed: 1
time_limit_s: 900
world:
  drifts:
    - {name: main, centreline: [[-5, 0], [90, 0]], width_m: 4}
  rails:
    - {polyline: [[-4, 0], [85, 0]], floor_z_m: 0}
  start: {x_m: 0, y_m: 1.0, yaw_rad: 0}
core:
  supervisor:
    mission_distance_m_max: 60
expectations:
  - {id: rails_le_10pct, requirement: REQ-6, kind: rails_pct_max, pct: 10}
  - {id: never_collided, requirement: REQ-1, kind: never_collided}
  - {id: retract_on_budget, requirement: REQ-8, kind: state_reached, state: retract, driven_m_min: 59, driven_m_max: 62}
  - {id: exit_at_portal, requirement: REQ-2, kind: exited_near_start, radius_m: 5}
