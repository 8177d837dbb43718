# A small lattice for the tests: few maneuvers, coarse collocation, so that it solves in well
# under a second.
name: tiny test lattice
resolution: 1.0
headings: [[1, 0], [2, 1], [1, 1], [1, 2], [0, 1], [-1, 2], [-1, 1], [-2, 1],
           [-1, 0], [-2, -1], [-1, -1], [-1, -2], [0, -1], [1, -2], [1, -1], [2, -1]]
backward: true
intervals: 20
validation_tolerance: 0.1
bounds: {margin: 0.05}        # coarse collocation: keep the nodes further inside the bounds
bodies:
  - {front: 5.9, rear: 1.6, width: 2.5}
  - {front: 1.0, rear: 1.0, width: 2.5}
  - {front: 9.5, rear: 2.0, width: 2.5}
maneuvers:
  - {from: 0, to: 0, end: [2, 0]}
  - {from: 0, to: 2}
  - {from: 2, to: 2, end: [1, 1]}
  - {from: 2, to: 4}
  - {from: 0, to: 0, end: [24, 2]}
