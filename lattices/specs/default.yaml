# The default lattice for the truck with a dolly-steered trailer (models/vehicles/truck-dolly-trailer.yaml).
# Thesis Section 3.5.1 / Paper E: a 1 m grid for the semitrailer's axle, 16 headings that land on
# grid points, the straight configuration at every vertex, forward primitives by optimal control
# (3.3) and backward ones by time reversal.  docs/lattice.md explains every key.
name: default truck-dolly-trailer lattice
resolution: 1.0                # [m] grid of the semitrailer axle (x3, y3)
# Heading theta3 = atan2(b, a) of each integer direction (a, b): non-uniform, but every heading
# has a grid point on its line; closed under rotation by 90 deg and mirroring.
headings: [[1, 0], [2, 1], [1, 1], [1, 2], [0, 1], [-1, 2], [-1, 1], [-2, 1],
           [-1, 0], [-2, -1], [-1, -1], [-1, -2], [0, -1], [1, -2], [1, -1], [2, -1]]
vertex_curvatures: [0.0]       # circular equilibria at vertices: the straight one
backward: true                 # backward primitives by time reversal of the forward ones
bounds:
  max_steering_angle: 0.7854   # [rad] (0: the vehicle's)
  max_steering_rate: 0.8       # [rad/m] |omega| = |d alpha / ds|
  max_steering_acceleration: 1.0  # [rad/m^2] |u|
  max_joint_angle: 0.8         # [rad] |beta3|, |beta2| (checked inside the domain of definition)
  max_length: 120              # [m]
  margin: 0.01                 # [rad, rad/m] the collocation nodes keep this far inside the bounds
cost: {alpha: 1.0, omega: 10.0, u: 1.0}   # int (1 + alpha^2 + 10 omega^2 + u^2) ds
intervals: 60                  # collocation intervals per primitive
validation_tolerance: 0.02     # [m, rad] endpoint error after re-integration with RK4
reduction_factor: 1.1          # eta of the Pivtoraiko-Kelly reduction (0: keep all)
bodies:                        # oriented rectangles about each axle: truck, dolly, semitrailer
  - {front: 5.9, rear: 1.6, width: 2.5}
  - {front: 1.0, rear: 1.0, width: 2.5}
  - {front: 9.5, rear: 2.0, width: 2.5}
# Maneuvers from the three symmetry classes of start headings (0: axis, 1: (2,1), 2: diagonal);
# the other 13 start headings come from rotations and mirrors.  Without `end`, the end position
# is the free-end optimum rounded to the grid.
maneuvers:
  - {from: 0, to: 0, end: [2, 0]}    # straight
  - {from: 0, to: 1}                 # heading changes: 26.6, 45, 63.4, 90 deg
  - {from: 0, to: 2}
  - {from: 0, to: 3}
  - {from: 0, to: 4}
  - {from: 0, to: 0, end: [24, 1]}   # lane changes
  - {from: 0, to: 0, end: [30, 3]}
  - {from: 1, to: 1, end: [2, 1]}    # straight along (2, 1)
  - {from: 1, to: 2}
  - {from: 1, to: 3}
  - {from: 1, to: 4}
  - {from: 1, to: 0}
  - {from: 1, to: 15}
  - {from: 2, to: 2, end: [1, 1]}    # straight along the diagonal
  - {from: 2, to: 3}
  - {from: 2, to: 4}
  - {from: 2, to: 6}
