# Five targets photographed with a nadir camera whose footprint follows from its field of view
# and the flight altitude; start given as the CMAC SITL home plus a take-off leg long enough
# for the climb (so the take-off completes before the start waypoint); a camera
# trigger item where each target comes into view; loiter at the end.
schema_version: 1
name: camera_survey
description: Camera-derived footprint, home + take-off leg, camera triggers, tighter L1 (period 10)
vehicle:
  airspeed_m_s: 18
  bank_limit_deg: 45
  turn_radius_margin: 0.1
guidance:
  NAVL1_PERIOD: 10
  NAVL1_DAMPING: 0.75
  WP_RADIUS: 30
  YAW2SRV_DAMP: 0.5         # ArduPlane's sideslip controller on: coordinated turns (docs/MISSIONS.md)
  YAW2SRV_INT: 1.0
  YAW2SRV_SLIP: 2.0
sensor:
  camera:
    fov_along_deg: 70       # 2 * 120 m * tan(35 deg) = 168 m along the heading
    fov_across_deg: 55      # 2 * 120 m * tan(27.5 deg) = 125 m across
start:
  home: {lat: -35.363261, lon: 149.165230, alt_amsl_m: 584}
  heading_deg: 0
  takeoff_leg_m: 550       # > climb to 120 m at 5 m/s (432 m at 18 m/s) + 2 L1 (86 m)
altitude_m: 120
targets:
  - {name: C1, lat: -35.3563208, lon: 149.1645699}
  - {name: C2, lat: -35.3555997, lon: 149.1662202}
  - {name: C3, lat: -35.3545181, lon: 149.1650100}
  - {name: C4, lat: -35.3539773, lon: 149.1668803}
  - {name: C5, lat: -35.3528957, lon: 149.1656701}
planner:
  step_rad: 0.2
  algorithm: nilrta
  time_limit_s: 20
waypoints:
  cross_track_tolerance_m: 4
mission:
  autopilot: ardupilot
  takeoff: true
  end: loiter
  camera_trigger: true
