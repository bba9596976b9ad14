# Eight closely spaced targets (the paper's second series: 8 targets at dpsi = 0.25 rad) in a
# ~2.0 R_t x 1.8 R_t patch north of the ArduPilot CMAC SITL home.
schema_version: 1
name: eight_targets
description: Eight targets at CMAC, ArduPlane SITL, sideslip controller on, NAVL1_PERIOD 10
vehicle:
  airspeed_m_s: 22
  bank_limit_deg: 45
  turn_radius_margin: 0.1
guidance:                   # ArduPlane settings the plan is made for: set all of them on the vehicle
  NAVL1_PERIOD: 10          # plane.parm has 15; 10 follows the tight arcs closely (calibrated 7-20 s)
  NAVL1_DAMPING: 0.75
  WP_RADIUS: 50
  YAW2SRV_DAMP: 0.5         # ArduPlane's sideslip controller on (firmware default 0 = off): the SITL
  YAW2SRV_INT: 1.0          # plane then turns coordinated (1.0 of g tan(bank)/V instead of 0.8), so
  YAW2SRV_SLIP: 2.0         # the tight radius is 1.5 x the bank-limited radius (docs/MISSIONS.md)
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
