# adit parameters: every key with its unit and why. Keys left out keep these defaults.
vehicle:  # the vehicle's shape and limits (Groundhog defaults)
  width_m: 1.2  # [m] vehicle width (Groundhog: 1.2 m)
  length_m: 2  # [m] vehicle length, bumper to bumper (Groundhog: ~2 m)
  height_m: 1  # [m] vehicle height (Groundhog: 1 m)
  speed_mps_max: 0.5  # [m/s] largest |speed| commanded, either direction
  curvature_inv_m_max: 0.8  # [1/m] largest |curvature| commanded
  decel_mps2: 0.5  # [m/s^2] braking deceleration assumed by the stopping envelope
  latency_s: 0.2  # [s] command latency assumed by the stopping envelope
supervisor:  # mission supervisor: gas, watchdogs, budget, scans (docs/state-chart.md)
  ch4_warning_pct: 1  # [%] methane_warning event at this CH4 level (30 CFR 57.22306(b)(1))
  ch4_warning_hysteresis_pct: 0.1  # [%] methane_normal below warning minus this: no chatter
  ch4_retract_pct: 1.5  # [%] retract at this CH4 level (30 CFR 57.22306(b)(2))
  ch4_abort_pct: 2  # [%] abort (de-energise) at this CH4 level (30 CFR 27.22(b)(3))
  gas_watchdog_enabled: true  # retract when gas readings stop; off only for logs without a gas sensor
  gas_timeout_us: 5000000  # [us] gas readings older than this are a gas fault (30 CFR 27.21)
  laser_timeout_us: 1000000  # [us] horizontal laser silent longer than this blocks motion
  laser_resume_frames: 3  # laser frames in a row that lift a laser block
  mission_time_us_max: 7200000000  # [us] retract once this much time has passed since start
  mission_distance_m_max: 3000  # [m] retract once this far has been driven since start
  scan_interval_m: 5  # [m] distance driven between stationary 3-D scans
  tilt_rad_min: -0.7853981633974483  # [rad] tilt sweep lower end (set per rig)
  tilt_rad_max: 0.7853981633974483  # [rad] tilt sweep upper end (set per rig)
  tilt_tolerance_rad: 0.0174532925199433  # [rad] a sweep end counts as reached within this
  tilt_frames_min: 45  # tilt frames a complete sweep has at least
  scan_timeout_us: 120000000  # [us] give up a sweep after this long in scan
  exit_radius_m: 3  # [m] retract ends (exited) within this distance of the start
  heartbeat_period_us: 1000000  # [us] telemetry heartbeat period of frame time
reflex:  # safety reflex: the stopping envelope's margins
  side_margin_m: 0.15  # [m] envelope margin on each side of the vehicle
  front_margin_m: 0.3  # [m] envelope margin beyond the braking distance
gap_follower:  # explore behaviour until the planner lands: widest free gap
  free_range_m: 3  # [m] a beam at least this long is free
  no_return_is_free: false  # treat range 0 (no valid return) as free
  field_of_view_rad: 3.141592653589793  # [rad] beams within half of this of straight ahead take part
  clearance_m: 0.2  # [m] room each side of the vehicle a gap must leave
  lookahead_m: 2  # [m] pure-pursuit lookahead distance
  cruise_speed_mps: 0.3  # [m/s] speed on a straight, clear way
  turn_slowdown_m: 1  # [m] speed divided by 1 + this * |curvature|
  stop_range_m: 0.5  # [m] stop when the nearest return ahead is this close
  slow_range_m: 2  # [m] slow down when the nearest return ahead is closer
route:  # retract behaviour until the planner lands: reverse along the breadcrumbs
  breadcrumb_spacing_m: 0.5  # [m] distance between recorded breadcrumbs
  breadcrumbs_max: 8192  # breadcrumbs kept at most; thinned by half beyond
  lookahead_m: 1.5  # [m] pure-pursuit lookahead when reversing
  retract_speed_mps: 0.3  # [m/s] reversing speed on a straight route
  turn_slowdown_m: 1  # [m] speed divided by 1 + this * |curvature|
  goal_tolerance_m: 0.5  # [m] the start counts as reached within this
limits:  # command limits applied last: speed ramp
  ramp_enabled: true  # limit how fast |speed| may grow
  accel_mps2_max: 0.25  # [m/s^2] largest growth of |speed| (braking is never limited)
