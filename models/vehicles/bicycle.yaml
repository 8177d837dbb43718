# The kinematic bicycle model (2.11) alone: no trailers.  Wheelbase and steering limits of a
# mid-size car, illustrative.
name: kinematic bicycle
truck: {wheelbase: 2.7, hitch_offset: 0.0, max_steering_angle: 0.61, max_steering_rate: 1.0}
trailers: []
