# Five targets photographed with a nadir camera whose footprint follows from its field of view
# and the flight altitude; start given as the CMAC SITL home plus a take-off leg; a camera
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
sensor:
  camera:
    fov_along_deg: 60       # 2 * 150 m * tan(30 deg) = 173 m along the heading
    fov_across_deg: 45      # 2 * 150 m * tan(22.5 deg) = 124 m across
start:
  home: {lat: -35.363261, lon: 149.165230, alt_amsl_m: 584}
  heading_deg: 0
  takeoff_leg_m: 400
altitude_m: 150
targets:
  - {name: C1, lat: -35.3576728, lon: 149.1645699}
  - {name: C2, lat: -35.3569517, lon: 149.1662202}
  - {name: C3, lat: -35.3558701, lon: 149.1650100}
  - {name: C4, lat: -35.3553293, lon: 149.1668803}
  - {name: C5, lat: -35.3542477, lon: 149.1656701}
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
