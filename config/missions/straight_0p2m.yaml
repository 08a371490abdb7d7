# The robot graph's first drive (config/graphs/base_station.yaml, TELEOP=mission): 200 mm
# straight ahead at 20 mm/s (the thesis' drive speed), then stop. Planar control's ramps are symmetric, so the
# distance is the segment's.
name: straight_0p2m
description: 200 mm straight at 20 mm/s, stop
segments:
  - {duration_s: 0.5}
  - {linear_speed_m_s: 0.02, distance_m: 0.200}
  - {duration_s: 1.0}
end_hold_s: 0.5
