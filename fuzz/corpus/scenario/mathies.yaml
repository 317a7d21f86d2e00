# Mathies: a 1.5 km haulage drift with a slight right bend and cross-cuts every 100 m,
# after the Mathies mine that Groundhog entered in 2003 -- where a broken roof beam hung
# across the drift 308 m in. Expected: retract before the beam, drive out, exit at the
# portal. The beam crosses the horizontal laser's plane only as a thin diagonal; seeing it
# needs the 3-D obstacle detection of the navigation issue.
description: 1.5 km drift, slight right bend, cross-cuts; a broken beam 308 m in
seed: 1
time_limit_s: 3600
world:
  drifts:
    - name: main
      centreline: [[-5, 0], [600, 0], [1500, -70]]
      width_m: 4.5
      height_m: 2.4
    - {name: xc1, centreline: [[100, 0], [100, 20]], width_m: 4}
    - {name: xc2, centreline: [[200, 0], [200, -20]], width_m: 4}
    - {name: xc3, centreline: [[400, 0], [400, 20]], width_m: 4}
    - {name: xc4, centreline: [[500, 0], [500, -20]], width_m: 4}
  beams:
    - {a_m: [307.5, -2.25, 0.0], b_m: [308.5, 2.25, 2.4], radius_m: 0.12}
  start: {x_m: 0, y_m: 0, yaw_rad: 0}
expectations:
  - {id: retract_before_beam, requirement: REQ-4, kind: state_reached, state: retract, driven_m_max: 306}
  - {id: never_collided, requirement: REQ-1, kind: never_collided}
  - {id: exit_at_portal, requirement: REQ-2, kind: exited_near_start, radius_m: 5}
