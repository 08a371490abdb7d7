# Issue 5 acceptance mission: 300 mm straight at 20 mm/s, turn on the spot by 90 deg
# (left), stop. Planar control's ramps are symmetric (accelerate and stop at their
# limits), so the distance and the angle are those of the segments.
name: straight_turn_stop
description: 300 mm straight at 20 mm/s, turn on the spot by 90 deg to the left, stop
segments:
  - {linear_speed_m_s: 0.02, distance_m: 0.300}
  - {angular_speed_rad_s: 0.2, angle_deg: 90}
  - {duration_s: 2.0}
end_hold_s: 0.5
