vehicle:
  width_m: 1.5
supervisor:
  ch4_retract_pct: 1.2
  laser_timeout_us: 500000
route:
  lookahead_m: 2
