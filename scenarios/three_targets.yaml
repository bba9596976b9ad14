# Three closely spaced targets, the paper's footprint and step 0.2 rad (the planner's example scenario).
# Lengths in turn radii (turn_radius 1); heading in radians clockwise from North. Format: docs/PLANNER.md.
turn_radius: 1.0
step: 0.2
lookback: 2
footprint: {length: 1.2, width: 0.5}
start: {x: 0.3, y: -0.5, heading: 1.2}
targets: [[0.1, 0.4], [1.2, 0.9], [-0.3, 1.5]]
