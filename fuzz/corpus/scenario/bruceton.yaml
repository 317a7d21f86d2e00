# Bruceton: the real floor plan of the NIOSH research mine (fixtures/worlds/bruceton.png,
# made by the simulator's tools). A scripted driver takes the vehicle twice round the
# Experimental course's loops -- a 336 m figure of eight -- as people pushed the CMU mapping
# cart, while the core only maps: its commands are recorded but do not drive. Expected: the
# whole route is driven without touching the ribs, and the frames are there to map from.
# The route was planned on the raster (shortest path keeping 1.25 m from the rock, then
# simplified to 0.5 m).
description: Bruceton floor plan; scripted cart route round two loops (336 m); the core maps
seed: 1
time_limit_s: 1200
world:
  floor_plan:
    file: ../worlds/bruceton.png
    start_x_m: 207.88
    start_y_m: 204.38
    start_yaw_rad: 1.5922
sensors:
  tilt:
    enabled: false
driver:
  kind: route
  speed_mps: 0.5
  lookahead_m: 2.0
  route: [[207.88, 204.38], [206.62, 262.62], [236.88, 264.12], [246.88, 262.12], [245.62, 238.88],
          [246.12, 204.62], [259.38, 205.62], [260.38, 262.62], [246.88, 262.12], [245.62, 238.88],
          [246.12, 204.62], [227.88, 203.88], [207.88, 204.38]]
core:
  supervisor:
    scan_interval_m: 10000
expectations:
  - {id: route_driven, requirement: REQ-11, kind: driven_min, distance_m: 330}
  - {id: never_collided, requirement: REQ-1, kind: never_collided}
  - {id: core_not_aborted, requirement: REQ-11, kind: state_never, state: aborted}
