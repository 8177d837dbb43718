# Full-scale truck with a dolly-steered trailer (a general 2-trailer), thesis Section 2.4:
# L1 = 4.6 m, M1 = 1.7 m and alpha_max = 45 deg are the thesis's test vehicle.
# ILLUSTRATIVE VALUES: the thesis does not give the dolly and semitrailer lengths; L2 = 3.9 m and
# L3 = 8.0 m are typical values (../shared/reference/models.md section 1), not measurements.
# The steering-rate limit 0.8 rad/s is likewise illustrative.
# This is trailercert's default vehicle.
name: full-scale truck with dolly-steered trailer
truck: {wheelbase: 4.6, hitch_offset: 1.7, max_steering_angle: 0.7854, max_steering_rate: 0.8}
trailers:                       # from the truck backwards
  - {name: dolly, length: 3.9, hitch_offset: 0.0}        # L2, M2 (illustrative)
  - {name: semitrailer, length: 8.0, hitch_offset: 0.0}  # L3 (illustrative)
