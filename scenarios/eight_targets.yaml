# Eight targets in a 2 x 2 turn-radius square at 0.25 rad, the paper's second series: scenario seed 31003 of
# lrta_mav.bench.scenarios.paper_scenario, coordinates rounded to 0.001 R_t. k* = 33 moves (exact IDA* proves it
# in about a second); NILRTA* finds it too. Format: docs/PLANNER.md.
turn_radius: 1.0
step: 0.25
lookback: 2
footprint: {length: 1.2, width: 0.5}
start: {x: 0.942, y: 0.21, heading: 3.324}
targets:
  - [-0.362, -0.354]
  - [0.524, 0.702]
  - [-0.873, 0.292]
  - [0.588, 0.546]
  - [-0.497, 0.505]
  - [-0.144, 0.342]
  - [0.099, 0.529]
  - [-0.691, -0.975]
