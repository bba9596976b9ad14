# The paper's closely spaced three-target case (Howlett, McLain & Goodrich, Fig. 1/2), placed
# north of the ArduPilot CMAC SITL home (-35.363261, 149.165230). Start and targets are the
# PLANNER.md example scenario (in R_t units) scaled by R_t = 185 m (the guidance-rule radius at NAVL1_PERIOD 15);
# the footprint is the paper's 1.2 R_t x 0.5 R_t.
schema_version: 1
name: three_targets
description: Paper three-target case at CMAC, ArduPlane SITL, sideslip controller on, NAVL1_PERIOD 10
vehicle:
  airspeed_m_s: 22          # AIRSPEED_CRUISE of the SITL plane
  bank_limit_deg: 45        # ROLL_LIMIT_DEG
  turn_radius_margin: 0.1
guidance:                   # ArduPlane settings the plan is made for: set all of them on the vehicle
  NAVL1_PERIOD: 10          # plane.parm has 15; 10 follows the tight arcs closely (calibrated 7-20 s)
  NAVL1_DAMPING: 0.75
  WP_RADIUS: 50
  YAW2SRV_DAMP: 0.5         # ArduPlane's sideslip controller on (firmware default 0 = off): the SITL
  YAW2SRV_INT: 1.0          # plane then turns coordinated (1.0 of g tan(bank)/V instead of 0.8), so
  YAW2SRV_SLIP: 2.0         # the tight radius is 1.5 x the bank-limited radius (docs/MISSIONS.md)
sensor:
  length_m: 222             # 1.2 R_t
  width_m: 92               # 0.5 R_t
start:
  lat: -35.3560000
  lon: 149.1660000
  heading_deg: 68.75        # 1.2 rad
altitude_m: 100
targets:
  - {name: T1, lat: -35.3545013, lon: 149.1655935}
  - {name: T2, lat: -35.3536686, lon: 149.1678294}
  - {name: T3, lat: -35.3526695, lon: 149.1647804}
planner:
  step_rad: 0.2
  algorithm: nilrta
  time_limit_s: 20
waypoints:
  cross_track_tolerance_m: 5
mission:
  autopilot: ardupilot
  takeoff: true
  end: rtl
