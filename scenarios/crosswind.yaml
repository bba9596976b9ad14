# The three targets of three_targets.yaml in a wind of 0.3 x airspeed blowing to the East (from the West).
# Each move is an equal-air-time primitive; the air mass carries the aircraft 0.3 dS East per move, and
# the body-fixed footprint points along the air heading (the aircraft crabs). Format: docs/PLANNER.md.
turn_radius: 1.0
step: 0.2
lookback: 2
footprint: {length: 1.2, width: 0.5}
start: {x: 0.3, y: -0.5, heading: 1.2}
targets: [[0.1, 0.4], [1.2, 0.9], [-0.3, 1.5]]
wind: [0.3, 0.0]
