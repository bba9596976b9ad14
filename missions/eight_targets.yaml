# Eight closely spaced targets (the paper's second series: 8 targets at dpsi = 0.25 rad) in a
# ~2.0 R_t x 1.8 R_t patch north of the ArduPilot CMAC SITL home.
schema_version: 1
name: eight_targets
description: Eight targets at CMAC, ArduPlane SITL defaults (NAVL1_PERIOD 15)
vehicle:
  airspeed_m_s: 22
  bank_limit_deg: 45
  turn_radius_margin: 0.1
guidance:
  NAVL1_PERIOD: 15
  NAVL1_DAMPING: 0.75
  WP_RADIUS: 50
sensor:
  length_m: 222
  width_m: 92
start:
  lat: -35.3560000
  lon: 149.1660000
  heading_deg: 0
altitude_m: 100
targets:
  - {name: T1, lat: -35.3546678, lon: 149.1643739}
  - {name: T2, lat: -35.3548343, lon: 149.1660000}
  - {name: T3, lat: -35.3545013, lon: 149.1676261}
  - {name: T4, lat: -35.3533356, lon: 149.1649837}
  - {name: T5, lat: -35.3535021, lon: 149.1668131}
  - {name: T6, lat: -35.3530025, lon: 149.1682359}
  - {name: T7, lat: -35.3520034, lon: 149.1641707}
  - {name: T8, lat: -35.3518369, lon: 149.1664065}
planner:
  step_rad: 0.25
  algorithm: nilrta
  time_limit_s: 30
mission:
  autopilot: ardupilot
  end: rtl
