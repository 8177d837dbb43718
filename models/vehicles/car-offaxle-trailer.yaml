# A passenger car towing a small trailer on a ball hitch behind the rear axle (a general
# 1-trailer with an off-axle hitch).  Illustrative dimensions of a mid-size car and a 2.5 m
# trailer (hitch to axle): not a specific product.
name: car with off-axle trailer
truck: {wheelbase: 2.7, hitch_offset: 1.1, max_steering_angle: 0.61, max_steering_rate: 1.0}
trailers:
  - {name: trailer, length: 2.5, hitch_offset: 0.0}
